# Modelica Standard Library, Modelica.Mechanics.Rotational.Examples.CoupledClutches, as a
# driveline scenario (issue 25). Parameters read from the MSL source (github:modelica/
# ModelicaStandardLibrary, Modelica/Mechanics/Rotational/Examples/CoupledClutches.mo and
# Components/Clutch.mo, Interfaces/PartialFriction.mo):
#   J1..J4 = 1 kg·m²; J1.w(start = 10), the others 0; J4's flange_b is unconnected (the only
#   `Fixed` holds the torque source's support, so no member is grounded);
#   torque on J1 = sin1: amplitude 10 N·m, f = 5 Hz;
#   clutch1..3: Clutch(peak = 1.1, fn_max = 20), mu_pos default [0, 0.5] (so μ = 0.5 at every
#   slip: the table is constant), cgeo default 1; fn = fn_max · f_normalized;
#   clutch1: f_normalized = sin2: amplitude 1, f = 0.2 Hz, phase π/2 (a cosine, 0 at 1.25 s,
#   then negative: the clutch is free, fn ≤ 0);
#   clutch2: step1 (height 1) at T2 = 0.4 s; clutch3: step2 at T3 = 0.9 s;
#   experiment(StopTime = 1.5).
# MSL's clutch has w_rel = flange_b.w − flange_a.w; here slip = ω_a − ω_b, so each clutch's
# a is MSL's flange_b (the inertia after it) and the mode numbers are MSL's clutchX.mode
# (−1 backward, 0 stuck, +1 forward; MSL's 2 = free too).
name: coupled_clutches
kind: driveline
t_end_s: 1.5
sample_rate_Hz: 1000
solver:
  rtol: 1.0e-8
  atol: 1.0e-10
driveline:
  members:
    - {name: J1, J_kgm2: 1, w0_rad_s: 10}
    - {name: J2, J_kgm2: 1, w0_rad_s: 0}
    - {name: J3, J_kgm2: 1, w0_rad_s: 0}
    - {name: J4, J_kgm2: 1, w0_rad_s: 0}
  clutches:
    - name: clutch1
      a: J2
      b: J1
      fn: {kind: sine, amplitude_N: 20, f_Hz: 0.2, phase_rad: 1.5707963267948966}
      friction: {law: table, table_w_rad_s: [0], table_mu: [0.5], peak: 1.1}
    - name: clutch2
      a: J3
      b: J2
      fn: {kind: step, height_N: 20, start_time_s: 0.4}
      friction: {law: table, table_w_rad_s: [0], table_mu: [0.5], peak: 1.1}
    - name: clutch3
      a: J4
      b: J3
      fn: {kind: step, height_N: 20, start_time_s: 0.9}
      friction: {law: table, table_w_rad_s: [0], table_mu: [0.5], peak: 1.1}
  torques:
    - member: J1
      torque: {kind: sine, amplitude_Nm: 10, f_Hz: 5}
