# Paper scenario (e) (e_upshift_5_6_slope_b.yaml: the 5->6 upshift at 50 % throttle, 80 km/h)
# as a driveline: scenario (a)'s driveline (a_upshift_1_2_slope_a_driveline.yaml: the same
# members and sets) in 5th, C456 locked, the rotating clutch C35R (S2 ↔ S3, off-going) and the
# brake CB26 (on-coming) pressed by the powertrain's dual wedges with (e)'s orientations,
# holding current and block, and its 5->6 calibration file (../shifts/upshift_5_6.yaml) for
# the sequencer. CB26's slip in 5th is +ω_in: with orientation −1 the slope rule picks
# Slope B. 5th is 1 : 1, so every member starts at ω_out = v i_d / R_tr = 273.885 rad/s (80
# km/h), the engine at 2820 rpm, no twist; C35R starts stuck (its block at −0.1533 rad, −3 A).
# tests/io/driveline_shift_sequencer_test.cc compares its shift metrics with the powertrain's.
base: a_upshift_1_2_slope_a_driveline.yaml
set:
  name: e_upshift_5_6_slope_b_driveline
  t_end_s: 2.2
  driveline.clutches:
    - {name: C456, a: S2, b: C3}
    - {name: C35R, a: S2, b: S3}
    - {name: CB26, a: S3, b: ground}
  driveline.locked: [C456]
  driveline.wedge_actuators:
    - {clutch: CB26, orientation: -1, hardware: ../actuators/dual_wedge_consistent.yaml, current: 0}
    - {clutch: C35R, orientation: 1, hardware: ../actuators/dual_wedge_consistent.yaml, current: -3.0, theta_wb0_rad: -0.1533}
  driveline.shift.oncoming: CB26
  driveline.shift.offgoing: C35R
  driveline.shift.command_time_s: 0.6
  driveline.shift.time_limit_s: 1.5
  driveline.shift.calibration: ../shifts/upshift_5_6.yaml
  driveline.engines[0].throttle: 50
  driveline.members.crank.w0_rad_s: 295.3097094374406     # 2820 rpm
  driveline.members.S1.w0_rad_s: 273.88535031847135
  driveline.members.R1.w0_rad_s: 273.88535031847135
  driveline.members.C1.w0_rad_s: 273.88535031847135
  driveline.members.S2.w0_rad_s: 273.88535031847135
  driveline.members.R2.w0_rad_s: 273.88535031847135
  driveline.members.C2.w0_rad_s: 273.88535031847135
  driveline.members.S3.w0_rad_s: 273.88535031847135
  driveline.members.R3.w0_rad_s: 273.88535031847135
  driveline.members.C3.w0_rad_s: 273.88535031847135
  driveline.members.wheel.w0_rad_s: 273.88535031847135
