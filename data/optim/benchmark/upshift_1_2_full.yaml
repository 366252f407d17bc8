# Benchmark problem (issue 22): the 1->2 power-on upshift at 50 % throttle (scenario (a) from the
# shift command on, as upshift_1_2_slope_a.yaml) with every knot level and duration of the
# on-coming desired-F_n profile and the off-going one free: 14 variables. The objective and the
# constraints are those of upshift_1_2_slope_a.yaml (the hand calibration scores 3). No solver
# section: the default (auto). Reference objective: references.yaml.
name: upshift_1_2_full
scenario: ../../scenarios/a_shift_only_1_2.yaml
variables:
  # on-coming CB26
  - {parameter: "powertrain.shift.phases.fill.duration_s", lower: 0.05, upper: 0.15}
  - {parameter: "powertrain.shift.phases.fill.oncoming_force.F_n_N[2]", lower: 0, upper: 400}
  - {parameter: "powertrain.shift.phases.torque.duration_s", lower: 0.05, upper: 0.3}
  - {parameter: "powertrain.shift.phases.torque.oncoming_force.F_n_N[0]", lower: 0, upper: 600}
  - {parameter: "powertrain.shift.phases.torque.oncoming_force.F_n_N[1]", lower: 300, upper: 1200}
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[0]", lower: 400, upper: 1600}
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]", lower: 600, upper: 2500}
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.time_s[1]", lower: 0.01, upper: 0.3}
  - {parameter: "powertrain.shift.phases.inertia.oncoming_force.F_n_N[2]", lower: 800, upper: 3000}
  - {parameter: "powertrain.shift.phases.end.oncoming_force.F_n_N[1]", lower: 2000, upper: 3900}
  - {parameter: "powertrain.shift.phases.end.oncoming_force.time_s[1]", lower: 0.03, upper: 0.24}
  # off-going CB1R
  - {parameter: "powertrain.shift.phases.fill.offgoing_force.F_n_N[1]", lower: 1000, upper: 2500}
  - {parameter: "powertrain.shift.phases.torque.offgoing_force.F_n_N[0]", lower: 1000, upper: 2500}
  - {parameter: "powertrain.shift.phases.torque.offgoing_force.F_n_N[1]", lower: -1300, upper: 0}
objective:
  - {metric: shift.shift_time_s, reference: 0.424, weight: 1}           # s
  - {metric: shift.jerk_rms_m_s3, reference: 27.5, weight: 1}           # m/s³
  - {metric: shift.friction_energy.CB26_J, reference: 3510, weight: 1}  # J, on-coming clutch heat
constraints:
  - {metric: shift.shift_time_s, max: 0.6}           # the shift completes, in time (smooth form)
  - {metric: shift.peak_current_A, max: 4}           # A, motor current limit
  - {metric: shift.output_torque_dip_Nm, max: 150}   # N·m below the pre-shift output torque
  - {metric: shift.engine_flare_rpm, max: 300}       # rpm
  - {metric: shift.tie_up_torque_Nm, max: 100}       # N·m, both clutches carrying torque
  - {metric: shift.oncoming_peak_F_n_N, max: 4000}   # N
