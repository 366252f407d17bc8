# a_shift_only_1_2.yaml (scenario (a) from the shift command on) as a driveline: the state of
# the 50 % launch at 3.09 s (engine 3789 rpm, 24.5 km/h, output torque 330 N·m, CB1R block at
# -0.191 rad) and the command 10 ms later. The members' speeds are 1st gear's at that vehicle
# speed (ω_out = v i_d / R_tr = 83.877 rad/s; R1 = C2 = (1+K1)/K1 ω_out, S2 = (1+K2) R1,
# S3 = −K3 ω_out, S1 = C3 = R2 = 0), the output shaft's twist φ_C1 − φ_wheel = 330 / k_v.
# tests/io/driveline_shift_sequencer_test.cc runs both and compares every shift metric.
base: a_upshift_1_2_slope_a_driveline.yaml
set:
  name: a_shift_only_1_2_driveline
  t_end_s: 1.2
  driveline.shift.command_time_s: 0.01
  driveline.shift.calibration.command_time_s: 0.01
  driveline.engines[0].throttle: 50
  driveline.members.crank.w0_rad_s: 396.7831521483909     # 3789 rpm
  driveline.members.R1.w0_rad_s: 121.28591076098485
  driveline.members.C1.w0_rad_s: 83.87738853503184
  driveline.members.C1.phi0_rad: 0.022
  driveline.members.S2.w0_rad_s: 384.4884657033981
  driveline.members.C2.w0_rad_s: 121.28591076098485
  driveline.members.S3.w0_rad_s: -246.3478901273885
  driveline.members.R3.w0_rad_s: 83.87738853503184
  driveline.members.wheel.w0_rad_s: 83.87738853503184
  driveline.wedge_actuators[1].theta_wb0_rad: -0.191
