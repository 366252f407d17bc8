# 5->6 upshift at 50 % throttle: scenario (e), Slope B (data/shifts/upshift_5_6.yaml).
name: upshift_5_6
scenario: ../scenarios/e_upshift_5_6_slope_b.yaml
variables:
  - parameter: "powertrain.shift.phases.torque.duration_s"
    lower: 0.05
    upper: 0.3
  - parameter: "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]"
    lower: 136
    upper: 612
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[0]"
    lower: 170
    upper: 680
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]"
    lower: 182
    upper: 730
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.time_s[1]"
    lower: 0.01
    upper: 0.3
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]"
    lower: 192
    upper: 770
objective:   # weight * metric / reference; references = the shipped hand calibration's values
  - {metric: shift.shift_time_s, reference: 0.49, weight: 1}
  - {metric: shift.jerk_rms_m_s3, reference: 11.0, weight: 1}
  - {metric: shift.friction_energy.CB26_J, reference: 1691, weight: 1}
constraints:
  - {metric: shift.shift_time_s, max: 0.8}   # the shift completes in time (smooth form)
  - {metric: shift.peak_current_A, max: 4}   # A, I_max of the hardware
  - {metric: shift.output_torque_dip_Nm, max: 80}   # N·m
  - {metric: shift.engine_flare_rpm, max: 100}   # rpm
  - {metric: shift.tie_up_torque_Nm, max: 100}   # N·m
  - {metric: shift.oncoming_peak_F_n_N, max: 4000}   # N
# No solver section: the default, solver auto (optim/README.md), with its default budget.
