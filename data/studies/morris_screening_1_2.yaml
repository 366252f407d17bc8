# Morris screening of five actuator parameters on the 1->2 (Slope A): which matter for the
# shift? 20 trajectories × 6 points = 120 evaluations; μ* and σ in sensitivity.csv.
name: morris_screening_1_2
scenarios:
  - label: up12_A
    file: ../scenarios/a_shift_only_1_2.yaml
variables:
  - name: alpha_deg
    path: powertrain.wedge_actuators[0].hardware.alpha_deg
    range: {min: 8, max: 12}
  - name: n
    path: powertrain.wedge_actuators[0].hardware.n
    range: {min: 120, max: 200}
  - name: K_t_Nm_per_A
    path: powertrain.wedge_actuators[0].hardware.K_t_Nm_per_A
    range: {min: 0.02, max: 0.03}
  - name: k_wp_N_per_m
    path: powertrain.wedge_actuators[0].hardware.k_wp_N_per_m
    range: {min: 0.8e+6, max: 2.0e+6, scale: log}
  - name: R_m_ohm
    path: powertrain.wedge_actuators[0].hardware.R_m_ohm
    range: {min: 0.5, max: 2.0}
sampler: {kind: morris, points: 20, morris_levels: 4, seed: 11}
outputs:
  - shift.shift_time_s
  - shift.peak_current_A
  - shift.electrical_energy.CB26_J
  - shift.jerk_peak_m_s3
