base: sc_ok_bench.yaml
sets:
  name: x
