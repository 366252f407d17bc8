# α × n 3 × 3 grid on the 1->2 shift only (scenario a), each design judged with its own best
# calibration: per point, the on-coming F_n profile of data/optim/upshift_1_2_slope_a.yaml is
# re-optimised (BOBYQA, a small cap) before the outputs are taken (issue 9, nested calibration).
# Extra columns per scenario: calibration.objective, calibration.objective_initial,
# calibration.evaluations, calibration.feasible, calibration.status_code.
name: alpha_n_calibrated_1_2
scenarios:
  - label: up12_A
    file: ../scenarios/a_shift_only_1_2.yaml
variables:
  - name: alpha_deg
    path: powertrain.wedge_actuators[0].hardware.alpha_deg
    levels: [8, 10, 12]
  - name: n
    path: powertrain.wedge_actuators[0].hardware.n
    levels: [120, 160, 200]
sampler: {kind: full_factorial}
outputs:
  - shift.shift_time_s
  - shift.peak_current_A
  - shift.jerk_rms_m_s3
  - shift.friction_energy.CB26_J
  - statics.CB26.self_locking_margin_rel
statics_mu_factor: 1.2
objectives:
  - {output: up12_A.calibration.objective, sense: min}
  - {output: up12_A.statics.CB26.self_locking_margin_rel, sense: max}
calibration:
  problem: ../optim/upshift_1_2_slope_a.yaml
  solver: nlopt:LN_BOBYQA
  max_evaluations: 20
