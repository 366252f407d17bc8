base: sc_ok_bench.yaml
set:
  bench.actuator.alpha: 9
