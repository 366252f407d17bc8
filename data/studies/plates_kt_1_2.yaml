# Plate count (friction interfaces N of the CB26 pack) × motor torque constant K_t on the
# 1->2 (Slope A): a full factorial, 5 × 5.
name: plates_kt_1_2
scenarios:
  - label: up12_A
    file: ../scenarios/a_shift_only_1_2.yaml
variables:
  - name: N_interfaces
    path: powertrain.wedge_actuators[0].hardware.clutch.N_interfaces
    levels: [4, 6, 8, 10, 12]
    integer: true
  - name: K_t_Nm_per_A
    path: powertrain.wedge_actuators[0].hardware.K_t_Nm_per_A
    range: {min: 0.015, max: 0.035}
sampler: {kind: full_factorial, grid_levels: 5}
outputs:
  - shift.shift_time_s
  - shift.peak_current_A
  - shift.electrical_energy.CB26_J
  - shift.friction_energy.CB26_J
  - shift.jerk_peak_m_s3
objectives:
  - {output: up12_A.shift.shift_time_s, sense: min}
  - {output: up12_A.shift.electrical_energy.CB26_J, sense: min}
