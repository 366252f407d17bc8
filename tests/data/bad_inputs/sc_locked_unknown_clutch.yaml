name: gear1_throttle_steps
kind: powertrain
t_end_s: 0.01
sample_rate_Hz: 1000
solver:
  rtol: 1.0e-6
  atol: 1.0e-8
powertrain:
  engine: ../../../data/engine/gasoline_2p4l.yaml
  converter: ../../../data/converter/converter_k15.yaml
  gearbox: ../../../data/gearbox/6t40.yaml
  vehicle: ../../../data/vehicle/table2.yaml
  J_out_kgm2: 0.05
  locked: [C1234, C9]
  throttle:
    time_s:       [0.0, 0.5, 0.55, 1.2, 1.25]
    throttle_pct: [20,  20,  50,   50,  10]
  engine_speed0_rpm: 1500
  vehicle_speed0_kmh: 10
