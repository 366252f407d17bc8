# Actuator design optimisation (issue 10): the wedge angle α, the worm ratio n and the plate
# count N of the dual-wedge actuator (data/actuators/dual_wedge_consistent.yaml, the same part
# on every clutch), each design judged with its own best calibration of every shift, robust to
# a ±20 % friction spread (one calibration per shift serves all three friction cases), with a
# self-locking margin at μ_s + 20 %. The paper's design is α = 10°, n = 164, N = 8.
name: actuator_alpha_n
variables: []
paper: {alpha_deg: 10, n: 164}
shifts:
  - {name: up12_50pct, problem: ../../../data/optim/upshift_1_2_slope_a.yaml}
  - {name: up12_15pct, problem: ../../../data/optim/upshift_1_2_15pct.yaml,
     scenario: ../../../data/scenarios/g_shift_only_1_2_15pct.yaml}
  - {name: down21_power_off, problem: ../../../data/optim/downshift_2_1_power_off.yaml}
  - {name: up56, problem: ../../../data/optim/upshift_5_6.yaml}
friction:
  cases: [{mu_factor: 0.8}, {mu_factor: 1.0}, {mu_factor: 1.2}]
  aggregation: worst
constraints:
  self_locking_margin_min: 0.0    # not self-locking at μ_s · 1.2: (R_wb tan α − μ R_cp)/(μ R_cp) >= 0
  self_locking_mu_factor: 1.2
objective:   # each term = weight * metric / reference
  - {metric: calibration_objective, reference: 12, weight: 1}   # 4 shifts x 3 terms (hand = 1 each)
  - {metric: electrical_energy_J, reference: 30, weight: 0.5}   # J, all actuators, all shifts
pareto: {energy_levels: 3, margin_levels: 2, polish_evaluations: 2}   # 6 epsilon points
solver:   # sized for <= 10 min on 2 cores: ~90 designs x 4 shifts x 3 cases x ~15 simulations
  global: GN_DIRECT_L      # N rounded to the nearest integer here ...
  global_evaluations: 60
  local: LN_COBYLA         # ... and held at the global best's value here
  local_evaluations: 20
  inner: nlopt:LN_BOBYQA   # each shift's calibration, warm-started from the nearest design's
  inner_evaluations: 14
