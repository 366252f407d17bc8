# Bench fit (paper §6.1 bench, MODEL.md §7): μ_s, μ_k, ς, ξ (eq 21), k_wp, c_wp (eq 18),
# S_wb0 (eq 19), K_t (eq 12), η_worm and T_c_m (MODEL.md §2 losses) jointly over the four
# synthetic bench logs of data/logs/ (both slopes, 100 and 5 rpm; written by
# `wedgeshift synth-log data/logs/bench_synth.yaml`, whose `truth:` the fit should recover),
# plus the force sensor's offset per log. Run: wedgeshift fit data/fits/bench_fit.yaml --out runs/bench_fit
# Initial values: an engineer's guess within 5-15 % of the truth (not the shipped set: the
# shipped set chatters on Slope A at 100 rpm, and from 30 % off the local solver ends in a
# local minimum: s² = 23 with strongly correlated residuals, see README).
name: bench_fit
scenario: ../../../data/scenarios/f_bench_slope_a.yaml
sample_rate_Hz: 500
logs:
  - {file: ../../../data/logs/bench_A_100rpm.csv, mapping: /dev/zero}
  - {file: ../../../data/logs/bench_B_100rpm.csv, mapping: ../../../data/logs/bench_mapping.yaml}
  - {file: ../../../data/logs/bench_A_5rpm.csv, mapping: ../../../data/logs/bench_mapping.yaml}
  - {file: ../../../data/logs/bench_B_5rpm.csv, mapping: ../../../data/logs/bench_mapping.yaml}
drive:
  - {signal: current_cmd_A, profile: bench.current, tolerance: 0.0006}
# The plate speed drives the model from its own noisy log (no spikes on it: no median filter,
# whose loss of efficiency would only widen the intervals). Its noise reaches the estimates
# through the Stribeck term at 5 rpm; the fit counts it in σ (σ_drive, calib/fit.h).
  - {signal: plate_speed_rpm, profile: bench.plate_speed, tolerance: 2}
fit:
  - {signal: F_n_N, sigma: 15}
  - {signal: theta_m_rad, sigma: 0.02}
parameters:
  - {name: bench.actuator.clutch.mu_s, initial: 0.14, lower: 0.08, upper: 0.3}
  - {name: bench.actuator.clutch.mu_k, initial: 0.105, lower: 0.05, upper: 0.2}
  - {name: bench.actuator.clutch.varsigma_s_per_rad, initial: 5.5, lower: 0.5, upper: 50}
  - {name: bench.actuator.clutch.xi_s_per_m, initial: 110, lower: 10, upper: 1000}
  - {name: bench.actuator.k_wp_N_per_m, initial: 1.25e+6, lower: 3.0e+5, upper: 5.0e+6}
  - {name: bench.actuator.c_wp_Ns_per_m, initial: 170, lower: 1, upper: 2000}
  - {name: bench.actuator.S_wb0_m, initial: 0.00205, lower: 0.001, upper: 0.004}
  - {name: bench.actuator.K_t_Nm_per_A, initial: 0.026, lower: 0.01, upper: 0.06}
  - {name: bench.actuator.eta_worm, initial: 0.93, lower: 0.5, upper: 1.0}
  - {name: bench.actuator.T_c_m_Nm, initial: 0.0015, lower: 0.0, upper: 0.05, scale: 0.001}
  - {name: offset.F_n_N, per_log: true, initial: 0, lower: -300, upper: 300, scale: 10}
loss: {kind: huber, scale: 3}
solver: {max_iterations: 60, threads: 2}
