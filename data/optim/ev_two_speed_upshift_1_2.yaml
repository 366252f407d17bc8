# Optimise the second transmission's shift (issue 25): the two-speed EV gearbox's power-on
# 1->2 (../scenarios/ev_two_speed_upshift_1_2.yaml, a driveline, ~2-3 ms CPU per evaluation).
# The free variables are the on-coming clutch C2's normal-force ramp (its level at the knee,
# the knee's time, its final level) and the off-going brake B1's release (when its force
# starts to fall and when it is gone). A driveline has no sensitivities: the default solver
# (auto) runs its sample, local and restart stages and skips its exact-gradient stage;
# `--solver ipopt` needs `--gradients finite_difference` (docs/driveline.md).
#
# Objective: weight * metric / reference, the references being the shipped ramps' values, so
# the shipped calibration scores 1 per term (3 in all). The jerk is the central difference of
# the driveline's vehicle acceleration over the output rows (no jerk filter: it depends on
# sample_rate_Hz where the acceleration turns within a sample; docs/driveline.md).
name: ev_two_speed_upshift_1_2
scenario: ../scenarios/ev_two_speed_upshift_1_2.yaml
variables:
  - parameter: "driveline.clutches.C2.fn.table.fn_N[1]"     # N at the knee (2500 shipped)
    lower: 500
    upper: 8000
  - parameter: "driveline.clutches.C2.fn.table.time_s[1]"   # s, the knee (0.25)
    lower: 0.21
    upper: 0.39
  - parameter: "driveline.clutches.C2.fn.table.fn_N[2]"     # N from 0.4 s on (5000)
    lower: 1000
    upper: 8000
  - parameter: "driveline.clutches.B1.fn.table.time_s[0]"   # s, B1 starts to release (0.2)
    lower: 0.2                                              # not before the command
    upper: 0.35
  - parameter: "driveline.clutches.B1.fn.table.time_s[1]"   # s, B1 free (0.3)
    lower: 0.2
    upper: 0.5
objective:
  - {metric: clutch.C2.friction_work_J, reference: 4110, weight: 1}   # J, on-coming clutch heat
  - {metric: shift.shift_time_s, reference: 0.12, weight: 1}          # s, command to C2's lock
  - {metric: shift.jerk_rms_m_s3, reference: 77, weight: 1}           # m/s³, over the window
constraints:
  - {metric: shift.shift_time_s, max: 0.3}                # C2 locks within 0.3 s (a point
                                                          # where it never locks fails)
  - {metric: max.vehicle_shaft_torque_Nm, max: 450}       # N·m, the half-shaft's limit
  - {metric: shift.output_torque_dip_Nm, max: 600}        # N·m below the pre-shift torque
  - {metric: shift.output_torque_overshoot_Nm, max: 50}   # N·m above it
  - {metric: shift.engine_flare_rpm, max: 300}            # rpm, the motor's flare
# No solver section: the default, solver auto, with its default budget.
