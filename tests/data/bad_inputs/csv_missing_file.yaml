name: f_bench_slope_a
kind: bench
t_end_s: 0.01
sample_rate_Hz: 1000
solver:
  rtol: 1.0e-7
  atol: 1.0e-9
bench:
  actuator: ../../../data/actuators/dual_wedge_consistent.yaml
  orientation: 1
  plate_speed: 100          # rpm, constant
  current: {csv: csv/no_such.csv}
