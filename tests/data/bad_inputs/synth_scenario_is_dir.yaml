# Synthetic actuator-bench logs (paper §6.1 bench, MODEL.md §7): `wedgeshift synth-log
# data/logs/bench_synth.yaml --out data/logs` wrote data/logs/bench_*.csv and
# bench_mapping.yaml from this. The TRUE parameters below differ from the shipped consistent
# set (data/actuators/dual_wedge_consistent.yaml) on purpose: data/fits/bench_fit.yaml must
# find them. Staircase currents on both slopes (A: +, B: -) at 100 rpm and 5 rpm plate speed
# (at 5 rpm the Stribeck term of eq 21 still shows), logged at 1 kHz like the paper's bench,
# with Gaussian noise, 1 % spikes on the force, 50 µs sampling jitter, a force-sensor offset of
# +40 N, a 40 ms gap in the force channel, German column names in mA, kN and degrees.
scenario: ../../../data/scenarios
truth:
  bench.actuator.clutch.mu_s: 0.15
  bench.actuator.clutch.mu_k: 0.11
  bench.actuator.clutch.varsigma_s_per_rad: 5.0
  bench.actuator.clutch.xi_s_per_m: 120
  bench.actuator.k_wp_N_per_m: 1.2e+6
  bench.actuator.c_wp_Ns_per_m: 150
  bench.actuator.S_wb0_m: 0.0021
  bench.actuator.K_t_Nm_per_A: 0.027
  bench.actuator.eta_worm: 0.9
  bench.actuator.T_c_m_Nm: 0.002
seed: 8
sample_rate_Hz: 1000
jitter_s: 5.0e-5
spike_fraction: 0.01
spike_size: 12
separator: ";"
mapping: bench_mapping.yaml
time: {column: "Zeit [ms]", scale: 1.0e-3}
columns:
  - {signal: current_cmd_A, column: "I_soll [mA]", scale: 1.0e-3, resolution: 1}
  - {signal: theta_m_rad, column: "Motorwinkel [deg]", scale: 0.017453292519943295, sigma: 0.02}
  - {signal: F_n_N, column: "Kraft [kN]", scale: 1000, sigma: 15, offset: 40, spikes: true}
  - {signal: plate_speed_rpm, column: "n_Platte [1/min]", sigma: 0.3}
logs:
  - name: ../../escaped_log
    t_end_s: 1.5
    set:
      bench.plate_speed: 100
      bench.current: {time_s: [0, 0.05, 0.5, 0.55, 1.0, 1.05], current_A: [0, 1.5, 1.5, 3.0, 3.0, 0.8]}
  - name: bench_B_100rpm
    t_end_s: 1.5
    set:
      bench.plate_speed: 100
      bench.current: {time_s: [0, 0.05, 0.5, 0.55, 1.0, 1.05], current_A: [0, -2.0, -2.0, -4.0, -4.0, -1.0]}
  - name: bench_A_5rpm
    t_end_s: 1.5
    gap: {signal: F_n_N, start_s: 0.70, end_s: 0.74}
    set:
      bench.plate_speed: 5
      bench.current: {time_s: [0, 0.05, 0.6, 0.65, 1.1, 1.15], current_A: [0, 2.5, 2.5, 1.0, 1.0, 2.0]}
  - name: bench_B_5rpm
    t_end_s: 1.5
    set:
      bench.plate_speed: 5
      bench.current: {time_s: [0, 0.05, 0.6, 0.65, 1.1, 1.15], current_A: [0, -3.0, -3.0, -1.5, -1.5, -3.5]}
