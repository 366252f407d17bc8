# α × n of the on-coming CB26 actuator on the 1->2 shift only (scenario a from the command
# on): 1000 Latin-hypercube points, the fast study (issue 9 performance target).
name: alpha_n_shift_only_1_2
scenarios:
  - label: up12_A
    file: ../../../data/scenarios/a_shift_only_1_2.yaml
variables:
  - name: alpha_deg
    path: powertrain.wedge_actuators[0].hardware.alpha_deg
    range: {min: 6, max: 14}
  - name: n
    path: powertrain.wedge_actuators[0].hardware.n
    range: {min: 80, max: 240, scale: log}
sampler: {kind: lhs, points: 10000000, seed: 7}
outputs:
  - shift.shift_time_s
  - shift.peak_current_A
  - shift.electrical_energy.CB26_J
  - shift.friction_energy.CB26_J
  - shift.jerk_peak_m_s3
  - statics.CB26.self_locking_margin_rel
statics_mu_factor: 1.2
objectives:
  - {output: up12_A.shift.shift_time_s, sense: min}
  - {output: up12_A.shift.electrical_energy.CB26_J, sense: min}
  - {output: up12_A.statics.CB26.self_locking_margin_rel, sense: max}
