# Paper scenario (d) (d_downshift_2_1_slope_a.yaml: the power-off 2->1 at 0 % throttle, 30
# km/h) as a driveline: scenario (a)'s driveline (a_upshift_1_2_slope_a_driveline.yaml, the
# same members, sets, wedges and orientations) in 2nd, with the powertrain's 2->1 calibration
# file (../shifts/downshift_2_1_power_off.yaml) for the sequencer: on-coming CB1R, off-going
# CB26. The members' speeds are 2nd gear's at 30 km/h (ω_out = v i_d / R_tr = 102.707 rad/s;
# C3 = R2 = K3/(1+K3) ω_out, R1 = C2 = (1+K1)/K1 ω_out, S2 = (1+K2) R1 − K2 R2, S1 = S3 = 0),
# the engine at 2909 rpm, no twist; CB26 starts stuck (its block at −0.132 rad, −1.5 A).
# tests/io/driveline_shift_sequencer_test.cc compares its shift metrics with the powertrain's.
base: a_upshift_1_2_slope_a_driveline.yaml
set:
  name: d_downshift_2_1_slope_a_driveline
  t_end_s: 2.2
  driveline.shift.oncoming: CB1R
  driveline.shift.offgoing: CB26
  driveline.shift.kind: downshift
  driveline.shift.command_time_s: 0.5
  driveline.shift.time_limit_s: 1.5
  driveline.shift.calibration: ../shifts/downshift_2_1_power_off.yaml
  driveline.engines[0].throttle: 0
  driveline.members.crank.w0_rad_s: 304.6297676430903     # 2909 rpm
  driveline.members.R1.w0_rad_s: 148.51336011549165
  driveline.members.C1.w0_rad_s: 102.70700636942675
  driveline.members.S2.w0_rad_s: 304.530498134029
  driveline.members.R2.w0_rad_s: 76.61937457632877
  driveline.members.C2.w0_rad_s: 148.51336011549165
  driveline.members.R3.w0_rad_s: 102.70700636942675
  driveline.members.C3.w0_rad_s: 76.61937457632877
  driveline.members.wheel.w0_rad_s: 102.70700636942675
  driveline.wedge_actuators[0].current: -1.5
  driveline.wedge_actuators[0].theta_wb0_rad: -0.132
  driveline.wedge_actuators[1].current: 0
  driveline.wedge_actuators[1].theta_wb0_rad: 0
