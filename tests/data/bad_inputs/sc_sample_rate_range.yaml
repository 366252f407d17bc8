name: f_bench_slope_a
kind: bench
t_end_s: 0.01
sample_rate_Hz: 1e9
solver:
  rtol: 1.0e-7
  atol: 1.0e-9
bench:
  actuator: ../../../data/actuators/dual_wedge_consistent.yaml
  orientation: 1
  plate_speed: 100          # rpm, constant
  current:
    time_s:    [0.0, 0.05, 1.25, 1.30]
    current_A: [0.0, 2.0,  2.0,  0.0]
