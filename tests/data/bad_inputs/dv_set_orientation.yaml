base: sc_ok_bench.yaml
set:
  bench.orientation: 0
