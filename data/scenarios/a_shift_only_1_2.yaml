# Scenario (a) from the shift command on: the state of the 50 % launch at 3.09 s (engine
# 3789 rpm, 24.5 km/h, output torque 330 N·m, CB1R block at -0.191 rad; read off the (a) run)
# and the command 10 ms later. t_end_s = 1.2 leaves room for the metric window (lock + 0.3 s)
# of shifts up to 0.89 s (issue 20 §6: 0.75 s cut shifts longer than 0.44 s; a run whose
# window does not fit is refused, naming t_end_s). The shift benchmark of issue 3
# (tests/bench), and a quick way to iterate on the 1->2 calibration.
base: a_upshift_1_2_slope_a.yaml
set:
  name: a_shift_only_1_2
  t_end_s: 1.2
  powertrain.shift.command_time_s: 0.01
  powertrain.throttle: 50
  powertrain.engine_speed0_rpm: 3789
  powertrain.vehicle_speed0_kmh: 24.5
  powertrain.output_torque0_Nm: 330
  powertrain.wedge_actuators[1].theta_wb0_rad: -0.191
