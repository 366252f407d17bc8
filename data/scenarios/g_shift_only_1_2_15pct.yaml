# Scenario (g) from the shift command on, as a_shift_only_1_2.yaml is for (a): the state of
# the 15 % launch at 7.99 s (engine 2381.6 rpm, 15.614 km/h, output torque 79.92 N·m, CB1R held by
# its piston at 4 bar; read off the (g) run) and the command 10 ms later, to the lock plus
# ~0.5 s. A 1.4 s run instead of 9.5 s: the design optimiser (data/design/) calibrates this
# shift hundreds of times. Shift time 0.777 s as (g) (checked when it was made).
base: g_dyno_1_2_15pct.yaml
set:
  name: g_shift_only_1_2_15pct
  t_end_s: 1.4
  powertrain.shift.command_time_s: 0.01
  powertrain.throttle: 15
  powertrain.engine_speed0_rpm: 2381.55
  powertrain.vehicle_speed0_kmh: 15.6143
  powertrain.output_torque0_Nm: 79.92
