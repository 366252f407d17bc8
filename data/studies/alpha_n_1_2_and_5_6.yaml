# α × n of the CB26 actuator (the on-coming clutch of both shifts) judged on two shifts at
# once: the 1->2 on Slope A (scenario a from the command on) and the 5->6 on Slope B (scenario
# e). Full factorial 9 × 9; the self-locking margin is taken at μ_s + 20 % (worn or cold
# plates), and a design that self-locks there is infeasible.
name: alpha_n_1_2_and_5_6
scenarios:
  - label: up12_A
    file: ../scenarios/a_shift_only_1_2.yaml
  - label: up56_B
    file: ../scenarios/e_upshift_5_6_slope_b.yaml
variables:
  - name: alpha_deg
    path: powertrain.wedge_actuators[0].hardware.alpha_deg
    range: {min: 6, max: 14}
  - name: n
    path: powertrain.wedge_actuators[0].hardware.n
    range: {min: 80, max: 240}
sampler: {kind: full_factorial, grid_levels: 9}
outputs:
  - shift.shift_time_s
  - shift.peak_current_A
  - shift.electrical_energy.CB26_J
  - shift.friction_energy.CB26_J
  - sum.shift.electrical_energy     # both actuators of the shift
  - statics.CB26.self_locking_margin_rel
  - statics.CB26.slope_A_slip_negative_N_per_A
  - statics.CB26.slope_B_slip_positive_N_per_A
statics_mu_factor: 1.2
objectives:
  - {output: up12_A.shift.shift_time_s, sense: min}
  - {output: up56_B.shift.shift_time_s, sense: min}
  - {output: up12_A.sum.shift.electrical_energy, sense: min}
constraints:
  - {output: up12_A.statics.CB26.self_locking_margin_rel, min: 0}
