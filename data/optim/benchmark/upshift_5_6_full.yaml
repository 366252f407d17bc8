# Benchmark problem (issue 22): the 5->6 upshift at 50 % throttle (scenario (e), Slope B, as
# ../upshift_5_6.yaml) with every knot level and duration of the on-coming desired-F_n profile
# and the off-going one free: 14 variables. The objective and the constraints are those of
# ../upshift_5_6.yaml. No solver section: the default (auto). Reference objective:
# references.yaml.
name: upshift_5_6_full
scenario: ../../scenarios/e_upshift_5_6_slope_b.yaml
variables:
  # on-coming
  - {parameter: "powertrain.shift.phases.fill.duration_s", lower: 0.05, upper: 0.15}
  - {parameter: "powertrain.shift.phases.fill.oncoming_force.F_n_N[2]", lower: 0, upper: 200}
  - {parameter: "powertrain.shift.phases.torque.duration_s", lower: 0.05, upper: 0.3}
  - {parameter: "powertrain.shift.phases.torque.oncoming_force.F_n_N[0]", lower: 0, upper: 300}
  - {parameter: "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]", lower: 136, upper: 612}
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[0]", lower: 170, upper: 680}
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]", lower: 182, upper: 730}
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.time_s[1]", lower: 0.01, upper: 0.3}
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]", lower: 192, upper: 770}
  - {parameter: "powertrain.shift.phases.end.oncoming_force.F_n_N[1]", lower: 400, upper: 2000}
  - {parameter: "powertrain.shift.phases.end.oncoming_force.time_s[1]", lower: 0.03, upper: 0.24}
  # off-going
  - {parameter: "powertrain.shift.phases.fill.offgoing_force.F_n_N[1]", lower: 400, upper: 1500}
  - {parameter: "powertrain.shift.phases.torque.offgoing_force.F_n_N[0]", lower: 400, upper: 1500}
  - {parameter: "powertrain.shift.phases.torque.offgoing_force.F_n_N[1]", lower: -1300, upper: 0}
objective:   # weight * metric / reference; references = the shipped hand calibration's values
  - {metric: shift.shift_time_s, reference: 0.49, weight: 1}
  - {metric: shift.jerk_rms_m_s3, reference: 11.0, weight: 1}
  - {metric: shift.friction_energy.CB26_J, reference: 1691, weight: 1}
constraints:
  - {metric: shift.shift_time_s, max: 0.8}
  - {metric: shift.peak_current_A, max: 4}
  - {metric: shift.output_torque_dip_Nm, max: 80}
  - {metric: shift.engine_flare_rpm, max: 100}
  - {metric: shift.tie_up_torque_Nm, max: 100}
  - {metric: shift.oncoming_peak_F_n_N, max: 4000}
