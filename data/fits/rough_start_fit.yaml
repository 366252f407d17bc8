# Fitting from an engineer's rough guess (issue 23, calib/README.md "Fitting from a rough
# guess"): the two bench logs of data/logs/rough_synth.yaml (Slope A at 100 rpm, Slope B at
# 150 rpm; truth mu_s 0.15, mu_k 0.11, k_wp 1.2e6, c_wp 150, S_wb0 0.0021, K_t 0.027, force
# offsets +25 / -15 N), started 30-45 % off the truth in every parameter. What the tool does
# without hand staging:
#  - mu_s: the slip never falls below ~44 rpm, so no fitted signal depends on it: named and
#    held at its initial value (it would follow mu_k up where mu_s >= mu_k needs it, so
#    fitted.yaml always simulates);
#  - the single solve from here ends in a wrong basin (s² >> 1, autocorrelated residuals), so
#    the continuation over the data (20 %, 40 %, 70 %, all of each log) takes over.
# Run: wedgeshift fit data/fits/rough_start_fit.yaml --out runs/rough_start_fit
name: rough_start_fit
scenario: ../scenarios/f_bench_slope_a.yaml
sample_rate_Hz: 500
logs:
  - {file: ../logs/rough_A_100rpm.csv, mapping: ../logs/rough_mapping.yaml}
  - {file: ../logs/rough_B_150rpm.csv, mapping: ../logs/rough_mapping.yaml}
drive:
  - {signal: current_cmd_A, profile: bench.current, tolerance: auto}
  - {signal: plate_speed_rpm, profile: bench.plate_speed, tolerance: auto}
fit:
  - {signal: F_n_N, sigma: 15}
  - {signal: theta_m_rad, sigma: 0.02}
parameters:
  - {name: bench.actuator.clutch.mu_s, initial: 0.21, lower: 0.05, upper: 0.4}
  - {name: bench.actuator.clutch.mu_k, initial: 0.154, lower: 0.05, upper: 0.3}
  - {name: bench.actuator.k_wp_N_per_m, initial: 7.2e+5, lower: 2.0e+5, upper: 5.0e+6, scale: 1.2e+6}
  - {name: bench.actuator.c_wp_Ns_per_m, initial: 210, lower: 1, upper: 2000, scale: 150}
  - {name: bench.actuator.S_wb0_m, initial: 0.00294, lower: 0.0005, upper: 0.004, scale: 0.002}
  - {name: bench.actuator.K_t_Nm_per_A, initial: 0.0165, lower: 0.008, upper: 0.06, scale: 0.025}
  - {name: offset.F_n_N, per_log: true, initial: 0, lower: -300, upper: 300, scale: 10}
loss: {kind: huber, scale: 3}
solver: {max_iterations: 60, threads: 2}
