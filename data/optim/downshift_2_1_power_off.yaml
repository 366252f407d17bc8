# 2->1 power-off downshift: scenario (d), Slope A (data/shifts/downshift_2_1_power_off.yaml).
name: downshift_2_1_power_off
scenario: ../scenarios/d_downshift_2_1_slope_a.yaml
variables:
  - parameter: "powertrain.shift.phases.fill.duration_s"
    lower: 0.04
    upper: 0.2
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]"
    lower: 600
    upper: 2600
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.time_s[1]"
    lower: 0.01
    upper: 0.3
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]"
    lower: 600
    upper: 2600
  - parameter: "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]"
    lower: 300
    upper: 1500
objective:   # weight * metric / reference; references = the shipped hand calibration's values
  - {metric: shift.shift_time_s, reference: 0.817, weight: 1}
  - {metric: shift.jerk_rms_m_s3, reference: 8.6, weight: 1}
  - {metric: shift.friction_energy.CB1R_J, reference: 2649, weight: 1}
constraints:
  - {metric: shift.shift_time_s, max: 1.2}   # the shift completes in time (smooth form)
  - {metric: shift.peak_current_A, max: 4}   # A, I_max of the hardware
  - {metric: shift.output_torque_dip_Nm, max: 300}   # N·m
  - {metric: shift.engine_flare_rpm, max: 300}   # rpm
  - {metric: shift.tie_up_torque_Nm, max: 100}   # N·m
  - {metric: shift.oncoming_peak_F_n_N, max: 4000}   # N
# No solver section: the default, solver auto (optim/README.md), with its default budget.
