# A small calibration problem for the design tests (tests/design/): the 1->2 shift only (scenario
# a), two free knots of the inertia-phase force, loose limits.
name: tiny_upshift
scenario: ../../../data/scenarios/a_shift_only_1_2.yaml
variables:
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]", lower: 600, upper: 2500}
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]", lower: 800, upper: 3000}
objective:
  - {metric: shift.shift_time_s, reference: 0.424, weight: 1}
  - {metric: shift.jerk_rms_m_s3, reference: 27.5, weight: 1}
constraints:
  - {metric: shift.shift_time_s, max: 0.7}
  - {metric: shift.peak_current_A, max: 4}
  - {metric: shift.output_torque_dip_Nm, max: 300}
solver: {name: "nlopt:LN_BOBYQA", max_evaluations: 5, tol: 1e-3}
