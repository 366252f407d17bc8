# The shift plan behind data/{scenarios,shifts,optim}/all_shifts/: which shifts, at which
# throttles, from which operating point, with which objective limits. Read by
# docs/scripts/gen_all_shifts.py (README.md); everything else in those files is computed
# (settle runs, statics, the gear table) or taken from the 1->2 problem family.
name: all_shifts
layout: 6t40_wedge.yaml
hydraulic_layout: 6t40_hydraulic.yaml
powertrain:
  engine: ../engine/gasoline_2p4l.yaml
  converter: ../converter/converter_k15.yaml
  gearbox: ../gearbox/6t40.yaml
  vehicle: ../vehicle/table2.yaml
settle_time_s: 0.8        # the old gear at constant throttle before the state is read off (it starts
                          # below the shift point by what it gains, so that it ends there)
command_time_s: 0.02      # shift command in the generated scenarios (the state is settled)
# Shift points (chosen, a plausible 6T40 schedule): gearbox input speed in the old gear at
# the command. Power-on upshifts higher with throttle; kick-downs (power-on 3->2, 2->1) from
# a part-load cruise; power-off (coast) downshifts where the new gear's input reaches the
# given speed.
upshift_input_rpm: {15: 2300, 30: 3000, 50: 3800}
kickdown_input_rpm: {15: 1700, 30: 1900, 50: 2100}
power_off_new_gear_input_rpm: 2200
shifts:
  - {from_gear: "1", to_gear: "2", kind: upshift, throttle_pct: [15, 30, 50]}
  - {from_gear: "2", to_gear: "3", kind: upshift, throttle_pct: [15, 30, 50]}
  - {from_gear: "3", to_gear: "4", kind: upshift, throttle_pct: [15, 30, 50]}
  - {from_gear: "4", to_gear: "5", kind: upshift, throttle_pct: [15, 30, 50]}
  - {from_gear: "5", to_gear: "6", kind: upshift, throttle_pct: [15, 30, 50]}
  - {from_gear: "6", to_gear: "5", kind: power_off, throttle_pct: [0]}
  - {from_gear: "5", to_gear: "4", kind: power_off, throttle_pct: [0]}
  - {from_gear: "4", to_gear: "3", kind: power_off, throttle_pct: [0]}
  - {from_gear: "3", to_gear: "2", kind: power_off, throttle_pct: [0]}
  - {from_gear: "2", to_gear: "1", kind: power_off, throttle_pct: [0]}
  - {from_gear: "3", to_gear: "2", kind: kickdown, throttle_pct: [15, 30, 50]}
  - {from_gear: "2", to_gear: "1", kind: kickdown, throttle_pct: [15, 30, 50]}
# Constraint limits per family, as the shipped problems: the 1->2 at 15 % (dyno) and at
# 30/50 %, the 2->1 power-off; kick-downs as the power-on upshift of their throttle but with
# the flare limit measured above the target gear's synchronous speed (shift_metrics).
limits:
  light:     {shift_time_s: 1.0, output_torque_dip_Nm: 50, engine_flare_rpm: 150}    # 15 %
  part:      {shift_time_s: 0.6, output_torque_dip_Nm: 150, engine_flare_rpm: 300}   # 30, 50 %
  power_off: {shift_time_s: 1.2, output_torque_dip_Nm: 300, engine_flare_rpm: 300}
  common:    {peak_current_A: 4, tie_up_torque_Nm: 100, oncoming_peak_F_n_N: 4000}
# Kick-downs (power-on downshifts): the power-on family's limits of their throttle, except two
# derived per operating point from the model (gen_all_shifts.py limits(), README.md "Kick-down
# limits"). No engine-torque intervention: the engine alone raises its own and the input's
# speed, so the inertia phase lasts at least t_I,min = (J_e + J_t) dw_in / T_e, the output
# torque at zero all that time.
# - dip <= the pre-shift output torque: the output may sag to zero but not reverse (a reversal
#   crosses the driveline lash, and means the on-coming clutch pulls the input up with the
#   car's energy).
# - shift time <= max(family, fill_s + t_I,min / engine_share + catch_s): engine_share is the
#   share of the engine's torque the inertia phase takes on average (chosen 0.5: the output
#   keeps on average half its torque); fill_s, catch_s the generated calibration's fill phase
#   and the on-coming catch after sync.
kickdown_limits: {engine_share: 0.5, fill_s: 0.08, catch_s: 0.05}
