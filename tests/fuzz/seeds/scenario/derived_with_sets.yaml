base: a_upshift_1_2_slope_a.yaml
set:
  name: fuzz_derived
  powertrain.shift.wrong_slope: true
#set t_end_s=0.5
#set powertrain.wedge_actuators[1].theta_wb0_rad=-0.1
#set powertrain.wedge_actuators.CB26.current={time_s: [0, 1], current_A: [0, 4]}
