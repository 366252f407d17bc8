name: c_upshift_1_2_hydraulic
kind: powertrain
t_end_s: 4.4
sample_rate_Hz: 1000
powertrain:
  engine: ../../../data/engine/gasoline_2p4l.yaml
  converter: ../../../data/converter/converter_k15.yaml
  gearbox: ../../../data/gearbox/6t40.yaml
  vehicle: ../../../data/vehicle/table2.yaml
  locked: [C1234]
  shift: ../../../data/shifts/upshift_1_2_50pct.yaml
  hydraulic_actuators:
    - clutch: CB26
      hardware: ../../../data/actuators/hydraulic_6t40.yaml
      pressure: 0
    - clutch: CB1R
      hardware: components/hyd_weak.yaml
      pressure: 5.0          # bar, holds 1st (2250 N) before the command
      p0_bar: 5.0
      s0_m: 0.0015           # filled
  throttle:
    time_s:       [0.0, 0.1]
    throttle_pct: [0,   50]
  engine_speed0_rpm: 800
  vehicle_speed0_kmh: 0
