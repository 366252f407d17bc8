# Dyno fit (paper §6.2, scenario (g)): the on-coming CB26's friction law (μ_s, μ_k of eq 21),
# the output shaft's stiffness and damping (k_v, c_v of A.31), the converter's capacity at its
# operating point (K at λ = 0.95, eq A.2) and the turbine inertia J_t, plus the output-torque
# sensor's offset, from the synthetic 1->2 dyno log of data/logs/ (written by
# `wedgeshift synth-log data/logs/dyno_synth.yaml`, whose `truth:` the fit should recover).
# The log covers 7.9-9.5 s; the model runs from the launch at 0 s with the scenario's own
# throttle and shift calibration (the log does not cover the launch, so the throttle is not
# driven from it: a profile held at the log's first value before 7.9 s would change the launch).
# Initial values: the scenario's own nominal values (what a user starts from, 7-25 % off the
# truth, μ_k below it). With the stick/slip physics the local solver alone reaches the truth from
# there (s² 0.910; with the old smooth-law log it ended at s² 46), and the fit keeps a multistart
# global stage for a user's worse start: the nominal start plus 7 Halton points
# in the bounds, 12 iterations each; the lowest screened cost and the nominal start are both
# polished to convergence and the lower wins (screened after 12 iterations the nominal start
# ranks 5th of 8, cost 35886, yet it polishes to the truth: s² 0.909; see README).
# Run: wedgeshift fit data/fits/dyno_fit.yaml --out runs/dyno_fit
name: dyno_fit
scenario: ../scenarios/g_dyno_1_2_15pct.yaml
sample_rate_Hz: 250
logs:
  - {file: ../logs/dyno_1_2_15pct.csv, mapping: ../logs/dyno_mapping.yaml, window_s: [7.9, 9.5]}
fit:
  - {signal: engine_speed_rpm, sigma: 3}
  - {signal: input_speed_rpm, sigma: 3}
  - {signal: output_speed_rpm, sigma: 1}
  - {signal: output_torque_Nm, sigma: 2}
  - {signal: CB26_F_n_N, sigma: 10}
parameters:
  - {name: "powertrain.wedge_actuators[0].hardware.clutch.mu_s", initial: 0.14, lower: 0.132, upper: 0.25}
  - {name: "powertrain.wedge_actuators[0].hardware.clutch.mu_k", initial: 0.12, lower: 0.08, upper: 0.2}
  - {name: powertrain.vehicle.k_v_Nm_per_rad, initial: 15000, lower: 3000, upper: 60000}
  - {name: powertrain.vehicle.c_v_Nms_per_rad, initial: 150, lower: 10, upper: 1000}
  - {name: "powertrain.converter.K_factor_rad_s_per_sqrtNm[12]", initial: 35, lower: 20, upper: 60}
  - {name: powertrain.converter.J_t_kgm2, initial: 0.06, lower: 0.02, upper: 0.2}
  - {name: offset.output_torque_Nm, initial: 0, lower: -50, upper: 50, scale: 1}
loss: {kind: huber, scale: 3}
# Central-difference Jacobians, kept on purpose: the exact ones (sensitivities) are the pointwise
# derivative of each sample and miss the jump of the sampled torque and speeds where the lock
# moves across a sample. Since K_factor[12] and J_t reach the sensitivities (the reduced inertia
# M(p) and the converter's pchip read through Par), `jacobian: exact` reaches the same minimum
# (s² 0.910 vs 0.910, every parameter within 0.1 σ; 37 iterations, 68 runs + the sensitivity
# runs, 7.4 s CPU / 4.7 s wall, against 63 iterations, 1155 runs, 13.5 s CPU / 7.8 s wall:
# session 5, calib/README.md), but its σ of μ_k and J_t are
# 2–2.5× smaller than central's, which see those jumps: central's are the cautious ones
# (calib/README.md). Before, with K_factor[12] and J_t held, exact ended in a wrong minimum.
solver: {max_iterations: 80, threads: 2, multistart: 8, screen_iterations: 12, jacobian: central}
