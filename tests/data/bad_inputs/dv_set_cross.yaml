base: sc_ok_bench.yaml
set:
  bench.actuator.clutch.mu_k: 1
