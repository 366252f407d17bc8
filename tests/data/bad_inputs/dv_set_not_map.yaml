base: sc_ok_bench.yaml
set: [1, 2]
