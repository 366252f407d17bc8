# 1->2 upshift at 15 % throttle: the dyno scenario (g) with its own calibration
# (data/shifts/upshift_1_2_15pct_dyno.yaml); a full 9.5 s run per evaluation (~0.1 s).
name: upshift_1_2_15pct
scenario: ../scenarios/g_dyno_1_2_15pct.yaml
variables:
  - parameter: "powertrain.shift.phases.torque.duration_s"
    lower: 0.05
    upper: 0.3
  - parameter: "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]"
    lower: 80
    upper: 360
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[0]"
    lower: 115
    upper: 460
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]"
    lower: 128
    upper: 510
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.time_s[1]"
    lower: 0.01
    upper: 0.3
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]"
    lower: 135
    upper: 540
objective:   # weight * metric / reference; references = the shipped hand calibration's values
  - {metric: shift.shift_time_s, reference: 0.777, weight: 1}
  - {metric: shift.jerk_rms_m_s3, reference: 4.77, weight: 1}
  - {metric: shift.friction_energy.CB26_J, reference: 1244, weight: 1}
constraints:
  - {metric: shift.shift_time_s, max: 1.0}   # the shift completes in time (smooth form)
  - {metric: shift.peak_current_A, max: 4}   # A, I_max of the hardware
  - {metric: shift.output_torque_dip_Nm, max: 50}   # N·m
  - {metric: shift.engine_flare_rpm, max: 150}   # rpm
  - {metric: shift.tie_up_torque_Nm, max: 100}   # N·m
  - {metric: shift.oncoming_peak_F_n_N, max: 4000}   # N
# No solver section: the default, solver auto (optim/README.md), with its default budget.
