# A sketch of a two-speed EV gearbox as a driveline (docs/driveline.md, "a transmission of
# your own"): motor → sun of one planetary set (K = 2); 1st: brake B1 holds the ring
# (ω_S = 3 ω_C); 2nd: clutch C2 locks sun to carrier (1 : 1); carrier → compliant half-shaft →
# wheel-side inertia with a road-load torque. A power-on 1→2 shift by two force ramps.
# Illustrative numbers, not a product's data; checked by tests/io/driveline_scenario_test.cc.
name: two_speed_sketch
kind: driveline
t_end_s: 1.0
sample_rate_Hz: 1000
solver: {rtol: 1.0e-8, atol: 1.0e-10}
driveline:
  members:
    - {name: motor, J_kgm2: 0.05, w0_rad_s: 300}
    - {name: sun, J_kgm2: 0.001, w0_rad_s: 300}
    - {name: ring, J_kgm2: 0.004, w0_rad_s: 0}
    - {name: carrier, J_kgm2: 0.01, w0_rad_s: 100}
    - {name: wheel, J_kgm2: 2.0, w0_rad_s: 100}
  gears:
    - {name: input, a: motor, b: sun, ratio: 1}        # the motor shaft is the sun's
  planetary_sets:
    - {name: P1, K: 2, sun: sun, ring: ring, carrier: carrier}
  shafts:
    - {name: halfshaft, a: carrier, b: wheel, c_Nm_per_rad: 5000, d_Nms_per_rad: 20}
  clutches:
    - name: B1                                          # 1st: ring to the case
      a: ring
      b: ground
      cgeo_m: 0.8                                       # 8 interfaces at 0.1 m
      fn: {kind: table, table: {time_s: [0.2, 0.3], fn_N: [5000, 0]}}
      friction: {law: hybrid, mu_s: 0.14, mu_k: 0.12, varsigma_s_per_rad: 6}
    - name: C2                                          # 2nd: sun to carrier
      a: sun
      b: carrier
      cgeo_m: 0.8
      fn: {kind: table, table: {time_s: [0.2, 0.35], fn_N: [0, 5000]}}
      friction: {law: hybrid, mu_s: 0.14, mu_k: 0.12, varsigma_s_per_rad: 6}
  torques:
    - {member: motor, torque: {kind: step, offset_Nm: 0, height_Nm: 100, start_time_s: 0}}
    - {member: wheel, torque: {kind: table, table: -150}}  # road load
