# Optimise the second transmission's shift (issue 25): the two-speed EV gearbox's power-on
# 1->2 with dual wedges on both clutches (../scenarios/ev_two_speed_wedge_upshift_1_2.yaml, a
# driveline; the powertrain's shift sequencer drives the wedges through
# ../shifts/ev_two_speed_upshift_1_2.yaml, position tracking). The free variables are the
# calibration's desired forces and ramp times: the on-coming C2's force at the end of the
# fill, its ramp in the torque phase (level and time), its level at the end of the inertia
# phase, and how fast the off-going B1 is released. A driveline has no sensitivities: the
# default solver (auto) runs its sample, local and restart stages and skips its
# exact-gradient stage; `--solver ipopt` needs `--gradients finite_difference`
# (docs/driveline.md).
#
# Objective: weight * metric / reference, the references being the shipped calibration's
# values, so it scores 1 per term (3 in all). The jerk is the filtered one (the jerk filter
# states of MODEL.md §4, as the powertrain's), independent of sample_rate_Hz.
name: ev_two_speed_upshift_1_2
scenario: ../scenarios/ev_two_speed_wedge_upshift_1_2.yaml
variables:
  - parameter: "driveline.shift.calibration.phases.fill.oncoming_force.F_n_N[1]"
    lower: 0                                               # N, C2 at the fill's end (400)
    upper: 1500
  - parameter: "driveline.shift.calibration.phases.torque.oncoming_force.F_n_N[1]"
    lower: 500                                             # N, C2 at the torque ramp's end (2500)
    upper: 5000
  - parameter: "driveline.shift.calibration.phases.torque.oncoming_force.time_s[1]"
    lower: 0.02                                            # s, that ramp's length (0.08)
    upper: 0.15
  - parameter: "driveline.shift.calibration.phases.torque.offgoing_force.time_s[1]"
    lower: 0.02                                            # s, B1's release ramp (0.08)
    upper: 0.15
  - parameter: "driveline.shift.calibration.phases.inertia.oncoming_force.F_n_N[1]"
    lower: 1000                                            # N, C2 at the inertia phase's end (3000)
    upper: 6000
objective:
  - {metric: clutch.C2.friction_work_J, reference: 3270, weight: 1}   # J, on-coming clutch heat
  - {metric: shift.shift_time_s, reference: 0.2026, weight: 1}        # s, command to C2's lock
  - {metric: shift.jerk_rms_m_s3, reference: 13.32, weight: 1}        # m/s³, over the window
constraints:
  - {metric: shift.shift_time_s, max: 0.3}                # C2 locks within 0.3 s (a point
                                                          # where it never locks fails)
  - {metric: max.vehicle_shaft_torque_Nm, max: 450}       # N·m, the half-shaft's limit
  - {metric: shift.output_torque_dip_Nm, max: 600}        # N·m below the pre-shift torque
  - {metric: shift.output_torque_overshoot_Nm, max: 50}   # N·m above it
  - {metric: shift.engine_flare_rpm, max: 300}            # rpm, the motor's flare
# No solver section: the default, solver auto, with its default budget.
