# wedge_bench.yaml with a free disc of 0.5 kg·m² in place of the dyno-held plate: the dual
# wedge brakes it to rest, the clutch locks and holds it (the block's held interface), and
# frees it when the current falls. tests/io/driveline_wedge_test.cc.
name: wedge_stop
kind: driveline
t_end_s: 1.5
sample_rate_Hz: 1000
solver:
  rtol: 1.0e-7
  atol: 1.0e-9
driveline:
  members:
    - {name: plate, J_kgm2: 0.5, w0_rad_s: 10.471975511965978}
  clutches:
    - {name: C, a: plate, b: ground}
  wedge_actuators:
    - clutch: C
      orientation: 1
      hardware: ../../../data/actuators/dual_wedge_consistent.yaml
      current:
        time_s:    [0.0, 0.05, 1.25, 1.30]
        current_A: [0.0, 2.0,  2.0,  0.0]
