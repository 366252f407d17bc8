# Small bench case for the calib tests: the Slope A bench of scenario (f) for 0.6 s with a
# current step 1.5 -> 2.5 A, with the worm losses on (η 0.9, T_c_m 2 mN·m: they damp the
# block, which otherwise chatters at 100 rpm with the shipped set).
base: ../../../data/scenarios/f_bench_slope_a.yaml
set:
  name: bench_small
  t_end_s: 0.6
  bench.actuator.eta_worm: 0.9
  bench.actuator.T_c_m_Nm: 0.002
  bench.current: {time_s: [0, 0.05, 0.3, 0.35], current_A: [0, 1.5, 1.5, 2.5]}
