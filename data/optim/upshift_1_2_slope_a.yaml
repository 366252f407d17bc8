# Optimise the 1->2 power-on upshift at 50 % throttle, Slope A (paper scenario (a), from the
# shift command on: data/scenarios/a_shift_only_1_2.yaml, ~5 ms per evaluation). The free
# variables are the on-coming desired-F_n profile of the torque and inertia phases (position
# tracking, data/shifts/upshift_1_2_50pct.yaml) and the torque phase's maximum length.
#
# Objective: each term is weight * metric / reference, the references being the shipped hand
# calibration's values, so the hand calibration scores 1 per term (3 in all) and a term's
# weight says how much a relative change of that metric counts.
name: upshift_1_2_slope_a
scenario: ../scenarios/a_shift_only_1_2.yaml
variables:
  - parameter: "powertrain.shift.phases.torque.duration_s"
    lower: 0.05
    upper: 0.3
  - parameter: "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]"
    lower: 300
    upper: 1200
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[0]"
    lower: 400
    upper: 1600
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]"
    lower: 600
    upper: 2500
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.time_s[1]"
    lower: 0.01
    upper: 0.3
  - parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]"
    lower: 800
    upper: 3000
objective:
  - {metric: shift.shift_time_s, reference: 0.424, weight: 1}           # s
  - {metric: shift.jerk_rms_m_s3, reference: 27.5, weight: 1}           # m/s³
  - {metric: shift.friction_energy.CB26_J, reference: 3510, weight: 1}  # J, on-coming clutch heat
constraints:
  - {metric: shift.shift_time_s, max: 0.6}           # the shift completes, in time (smooth form)
  - {metric: shift.peak_current_A, max: 4}           # A, motor current limit (I_max of the hardware)
  - {metric: shift.output_torque_dip_Nm, max: 150}   # N·m below the pre-shift output torque
  - {metric: shift.engine_flare_rpm, max: 300}       # rpm
  - {metric: shift.tie_up_torque_Nm, max: 100}       # N·m, both clutches carrying torque
  - {metric: shift.oncoming_peak_F_n_N, max: 4000}   # N
# No solver section: the default, solver auto (optim/README.md), with its default budget.
