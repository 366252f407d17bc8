# Friction robustness of the 1->2 (Slope A): μ_s and μ_k of both wedge actuators' plates each
# vary ±20 % (temperature, wear: USERS.md), as factors on the Table 1 values, sampled by
# Saltelli's scheme: Sobol' first and total indices with bootstrap intervals in
# sensitivity.csv and report.html. 256 base rows × (2 + 2) = 1024 evaluations.
name: friction_robustness_1_2
scenarios:
  - label: up12_A
    file: ../scenarios/a_shift_only_1_2.yaml
variables:
  - name: mu_s_factor
    paths:
      - powertrain.wedge_actuators[0].hardware.clutch.mu_s
      - powertrain.wedge_actuators[1].hardware.clutch.mu_s
    apply: factor
    distribution: {kind: uniform, min: 0.8, max: 1.2}
  - name: mu_k_factor
    paths:
      - powertrain.wedge_actuators[0].hardware.clutch.mu_k
      - powertrain.wedge_actuators[1].hardware.clutch.mu_k
    apply: factor
    distribution: {kind: uniform, min: 0.8, max: 1.2}
sampler: {kind: saltelli, points: 256, seed: 2026, bootstrap: 500}
outputs:
  - shift.shift_time_s
  - shift.peak_current_A
  - shift.jerk_peak_m_s3
  - shift.friction_energy.CB26_J
  - shift.electrical_energy.CB26_J
  - statics.CB26.self_locking_margin_rel
