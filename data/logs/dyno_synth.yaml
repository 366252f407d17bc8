# Synthetic transmission-dyno log of the 1->2 upshift at 15 % throttle (paper §6.2, scenario
# (g)): `wedgeshift synth-log data/logs/dyno_synth.yaml --out data/logs` wrote
# data/logs/dyno_1_2_15pct.csv and dyno_mapping.yaml. Logged at 1 kHz from 7.9 s (just before
# the shift at 8.0 s) to 9.5 s. The TRUE parameters differ from the shipped data on purpose:
# the on-coming CB26's friction law (μ_s, μ_k), the output shaft's stiffness and damping (A.31),
# the converter's capacity at its operating point (K at λ = 0.95, eq A.2) and the turbine
# inertia J_t. data/fits/dyno_fit.yaml must find them. Noise on every channel, 1 % spikes and a
# +8 N·m offset on the output-torque sensor, 50 µs jitter, a 30 ms gap in the force channel.
scenario: ../scenarios/g_dyno_1_2_15pct.yaml
truth:
  powertrain.wedge_actuators[0].hardware.clutch.mu_s: 0.15
  powertrain.wedge_actuators[0].hardware.clutch.mu_k: 0.13
  powertrain.vehicle.k_v_Nm_per_rad: 12000
  powertrain.vehicle.c_v_Nms_per_rad: 200
  powertrain.converter.K_factor_rad_s_per_sqrtNm[12]: 32
  powertrain.converter.J_t_kgm2: 0.07
seed: 12
sample_rate_Hz: 1000
jitter_s: 5.0e-5
spike_fraction: 0.01
spike_size: 12
separator: ";"
mapping: dyno_mapping.yaml
time: {column: "Zeit [s]", scale: 1}
columns:
  - {signal: throttle_pct, column: "Drosselklappe [%]", resolution: 0.1}
  - {signal: engine_speed_rpm, column: "n_Motor [1/min]", sigma: 3}
  - {signal: input_speed_rpm, column: "n_Turbine [1/min]", sigma: 3}
  - {signal: output_speed_rpm, column: "n_Abtrieb [1/min]", sigma: 1}
  - {signal: output_torque_Nm, column: "M_Abtrieb [Nm]", sigma: 2, offset: 8, spikes: true}
  - {signal: CB26_F_n_N, column: "Kraft_CB26 [kN]", scale: 1000, sigma: 10}
logs:
  - name: dyno_1_2_15pct
    start_s: 7.9
    t_end_s: 9.5
    gap: {signal: CB26_F_n_N, start_s: 8.6, end_s: 8.63}
