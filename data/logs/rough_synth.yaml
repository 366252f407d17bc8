# Synthetic bench logs for fitting from a rough guess (issue 23): `wedgeshift synth-log
# data/logs/rough_synth.yaml --out data/logs` wrote data/logs/rough_*.csv and rough_mapping.yaml.
# Slope A at 100 rpm and Slope B at 150 rpm plate speed: the slip at the wedge never falls
# below ~44 rpm, so e^(−ς|ω|) of eq 21 is < 1e-11 and mu_s changes no logged signal (MODEL.md
# §3): a parameter these logs cannot see. data/fits/rough_start_fit.yaml fits them from ~40 %
# off the truth; tests/calib/rough_start_test.cc from seeded random starts 30-50 % off.
# Each log has its own force-sensor offset (+25 N, -15 N), as two bench runs zeroed apart.
scenario: ../scenarios/f_bench_slope_a.yaml
truth:
  bench.actuator.clutch.mu_s: 0.15
  bench.actuator.clutch.mu_k: 0.11
  bench.actuator.k_wp_N_per_m: 1.2e+6
  bench.actuator.c_wp_Ns_per_m: 150
  bench.actuator.S_wb0_m: 0.0021
  bench.actuator.K_t_Nm_per_A: 0.027
seed: 23
sample_rate_Hz: 1000
jitter_s: 5.0e-5
spike_fraction: 0.01
spike_size: 10
separator: ","
mapping: rough_mapping.yaml
time: {column: "t [s]", scale: 1.0}
columns:
  - {signal: current_cmd_A, column: "I_cmd [A]", scale: 1.0, resolution: 0.001}
  - {signal: theta_m_rad, column: "motor_angle [rad]", scale: 1.0, sigma: 0.02}
  - {signal: F_n_N, column: "Fn_Sensor_1 [kN]", scale: 1000, sigma: 15, spikes: true}
  - {signal: plate_speed_rpm, column: "plate [rpm]", scale: 1.0, sigma: 0.3}
logs:
  - name: rough_A_100rpm
    t_end_s: 1.5
    offsets: {F_n_N: 25}
    set:
      bench.plate_speed: 100
      bench.current: {time_s: [0, 0.05, 0.5, 0.55, 1.0, 1.05], current_A: [0, 1.5, 1.5, 3.0, 3.0, 0.8]}
  - name: rough_B_150rpm
    t_end_s: 1.5
    offsets: {F_n_N: -15}
    gap: {signal: F_n_N, start_s: 0.70, end_s: 0.74}
    set:
      bench.plate_speed: 150
      bench.current: {time_s: [0, 0.05, 0.5, 0.55, 1.0, 1.05], current_A: [0, -2.0, -2.0, -4.0, -4.0, -1.0]}
