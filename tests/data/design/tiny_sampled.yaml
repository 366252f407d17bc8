# tiny_design.yaml with the sampled global stage: 6 scrambled Sobol designs in one parallel
# batch (threads or MPI ranks), then the COBYLA polish (tests/design/design_batch_test.cc).
name: tiny_sampled
variables:
  - {parameter: alpha_deg, lower: 9.5, upper: 12}
  - {parameter: n, lower: 140, upper: 200}
paper: {alpha_deg: 10, n: 164}
shifts:
  - {name: up12, problem: tiny_upshift.yaml}
friction:
  cases: [{mu_factor: 0.9}, {mu_factor: 1.1}]
  aggregation: worst
constraints: {self_locking_margin_min: 0.0, self_locking_mu_factor: 1.1}
objective:
  - {metric: calibration_objective, reference: 2, weight: 1}
  - {metric: electrical_energy_J, reference: 6, weight: 0.5}
pareto: {energy_levels: 2, margin_levels: 1, polish_evaluations: 0}
solver: {global: sampled, global_evaluations: 6, sampler: sobol, sampler_seed: 3, local: LN_COBYLA, local_evaluations: 3,
         inner: "nlopt:LN_BOBYQA", inner_evaluations: 5}
