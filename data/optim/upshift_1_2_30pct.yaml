# 1->2 upshift at 30 % throttle: scenario (a) (launch + shift, ~0.1 s per evaluation) with
# the throttle held at 30 %, the 50 % calibration as the start.
name: upshift_1_2_30pct
scenario: ../scenarios/a_upshift_1_2_slope_a.yaml
operating_points:
  - {name: 30pct, set: {powertrain.throttle: 30}}
variables:
  - parameter: "powertrain.shift.phases.torque.duration_s"
    lower: 0.05
    upper: 0.3
  - parameter: "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]"
    lower: 280
    upper: 1260
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[0]"
    lower: 350
    upper: 1400
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]"
    lower: 600
    upper: 2400
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.time_s[1]"
    lower: 0.01
    upper: 0.3
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]"
    lower: 750
    upper: 3000
objective:   # weight * metric / reference; references = the shipped hand calibration's values
  - {metric: shift.shift_time_s, reference: 0.282, weight: 1}
  - {metric: shift.jerk_rms_m_s3, reference: 32.9, weight: 1}
  - {metric: shift.friction_energy.CB26_J, reference: 816, weight: 1}
constraints:
  - {metric: shift.shift_time_s, max: 0.6}   # the shift completes in time (smooth form)
  - {metric: shift.peak_current_A, max: 4}   # A, I_max of the hardware
  - {metric: shift.output_torque_dip_Nm, max: 150}   # N·m
  - {metric: shift.engine_flare_rpm, max: 300}   # rpm
  - {metric: shift.tie_up_torque_Nm, max: 100}   # N·m
  - {metric: shift.oncoming_peak_F_n_N, max: 4000}   # N
# No solver section: the default, solver auto (optim/README.md), with its default budget.
