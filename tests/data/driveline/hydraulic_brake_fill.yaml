# A disc braked by the shipped hydraulic piston (data/actuators/hydraulic_6t40.yaml) through
# its whole fill: the pressure ramps to 5 bar, the piston strokes through the clearance, lands
# on the pack (F_n from 0), the brake engages at that instant and stops the disc.
# Checked by tests/io/driveline_hydraulic_test.cc.
name: hydraulic_brake_fill
kind: driveline
t_end_s: 0.6
sample_rate_Hz: 100
solver: {rtol: 1.0e-10, atol: 1.0e-12}
driveline:
  members:
    - {name: disc, J_kgm2: 1, w0_rad_s: 50}
  clutches:
    - {name: B, a: disc, b: ground}
  hydraulic_actuators:
    - clutch: B
      hardware: ../../../data/actuators/hydraulic_6t40.yaml
      pressure: {time_s: [0, 0.05], pressure_bar: [0, 5]}
