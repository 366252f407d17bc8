base: f_bench_slope_a.yaml
#set bench.actuator.alpha_deg=9.5
#set solver.max_steps=1000
