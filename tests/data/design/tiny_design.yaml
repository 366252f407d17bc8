# A tiny design problem for the design tests: α and n of the 1->2 shift-only scenario, two
# friction cases (±10 %), a handful of designs.
name: tiny_design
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
solver: {global: GN_DIRECT_L, global_evaluations: 4, local: LN_COBYLA, local_evaluations: 3,
         inner: "nlopt:LN_BOBYQA", inner_evaluations: 5}
