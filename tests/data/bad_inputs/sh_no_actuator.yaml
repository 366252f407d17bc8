name: a_upshift_1_2_slope_a
kind: powertrain
t_end_s: 4.4
sample_rate_Hz: 1000
powertrain:
  engine: ../../../data/engine/gasoline_2p4l.yaml
  converter: ../../../data/converter/converter_k15.yaml
  gearbox: ../../../data/gearbox/6t40.yaml
  vehicle: ../../../data/vehicle/table2.yaml
  locked: [C1234]
  shift: shifts/sh_no_actuator.yaml
  wedge_actuators:
    - clutch: CB26
      orientation: -1          # CB26 slips backwards in 1st: Slope A in the actuator frame
      hardware: ../../../data/actuators/dual_wedge_consistent.yaml
      current: 0
    - clutch: CB1R
      orientation: 1
      hardware: ../../../data/actuators/dual_wedge_consistent.yaml
      current: -2.5            # holding current before the shift command (Slope B)
      theta_wb0_rad: -0.18     # in contact on Slope B, about 1.5 kN
  throttle:
    time_s:       [0.0, 0.1]
    throttle_pct: [0,   50]
  engine_speed0_rpm: 800
  vehicle_speed0_kmh: 0
