# A second transmission (issue 25): a two-speed electric-vehicle gearbox as a driveline, with
# a power-on 1->2 upshift. Illustrative numbers (no product's data), on the paper's vehicle
# (data/vehicle/table2.yaml: its shaft k_v, c_v, J_v and road load).
#   motor ═ sun ─┐                  1st: brake B1 holds the ring, ω_sun = (1 + K) ω_carrier
#                P1 (K = 2) ─ carrier (gearbox output) ─k_v,c_v─ wheel ← road load
#   B1: ring ┤case                  2nd: clutch C2 locks sun to carrier, 1 : 1
#   C2: sun ─ carrier
# The motor is a torque source (120 N·m); the clutches' normal forces are prescribed ramps
# (a dual wedge on a clutch, `wedge_actuators:`, follows a current profile: docs/driveline.md). Capacities at 5 kN: μ_s cgeo F_n = 0.14 · 0.8 · 5000 = 560 N·m,
# against the ring's 1st-gear reaction K · 120 = 240 N·m.
# Start: 30 km/h in 1st (carrier ω = 30/3.6 · i_d / R_tr = 102.707 rad/s, motor 3 × that).
# Shift: C2 fills from 0.2 s (torque phase), B1 released over 0.2-0.3 s; C2 locks: 2nd.
# Checked by tests/io/driveline_ev_test.cc.
name: ev_two_speed_upshift_1_2
kind: driveline
t_end_s: 0.8
sample_rate_Hz: 1000
solver: {rtol: 1.0e-8, atol: 1.0e-10}
driveline:
  members:
    - {name: motor, J_kgm2: 0.04, w0_rad_s: 308.1210191082803}
    - {name: sun, J_kgm2: 0.002, w0_rad_s: 308.1210191082803}
    - {name: ring, J_kgm2: 0.006, w0_rad_s: 0}
    - {name: carrier, J_kgm2: 0.015, w0_rad_s: 102.70700636942675}
    - {name: wheel, J_kgm2: 0, w0_rad_s: 102.70700636942675}
  gears:
    - {name: input, a: motor, b: sun, ratio: 1}        # the motor shaft is the sun's
  planetary_sets:
    - {name: P1, K: 2, sun: sun, ring: ring, carrier: carrier}
  clutches:
    - name: B1
      a: ring
      b: ground
      cgeo_m: 0.8
      fn: {kind: table, table: {time_s: [0.2, 0.3], fn_N: [5000, 0]}}
      friction: {law: hybrid, mu_s: 0.14, mu_k: 0.12, varsigma_s_per_rad: 6}
    - name: C2
      a: sun
      b: carrier
      cgeo_m: 0.8
      fn: {kind: table, table: {time_s: [0.2, 0.25, 0.4], fn_N: [0, 2500, 5000]}}
      friction: {law: hybrid, mu_s: 0.14, mu_k: 0.12, varsigma_s_per_rad: 6}
  torques:
    - {member: motor, torque: {kind: step, height_Nm: 120, start_time_s: 0}}
  vehicles:
    - {name: vehicle, output: carrier, member: wheel, data: ../vehicle/table2.yaml}
  # The shift the run measures: the shift.* metrics (shift time, output-torque dip and
  # overshoot, jerk, flare, tie-up) over [0.2 s, C2's lock + 0.3 s] (docs/driveline.md).
  shift:
    oncoming: C2
    offgoing: B1
    command_time_s: 0.2
    vehicle: vehicle            # its shaft torque T_v is the output torque
    input: motor
    output: carrier
    time_limit_s: 0.4           # shift.completed: C2 locked within 0.4 s of the command
