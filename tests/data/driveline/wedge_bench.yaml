# The actuator bench of paper §6.1 (data/scenarios/f_bench_slope_a.yaml) as a driveline: the
# friction plate is a member of 1e4 kg·m² at 100 rpm (in place of the dyno's speed mode: the
# clutch's torque slows it by 0.24 % over the run), braked to ground by a clutch whose normal
# force is the dual-wedge actuator's, on the same current step.
# tests/io/driveline_wedge_test.cc compares it with the bench model.
name: wedge_bench
kind: driveline
t_end_s: 1.5
sample_rate_Hz: 1000
solver:
  rtol: 1.0e-7
  atol: 1.0e-9
driveline:
  members:
    - {name: plate, J_kgm2: 1.0e4, w0_rad_s: 10.471975511965978}
  clutches:
    - {name: C, a: plate, b: ground}
  wedge_actuators:
    - clutch: C
      orientation: 1
      hardware: ../../../data/actuators/dual_wedge_consistent.yaml
      current:
        time_s:    [0.0, 0.05, 1.25, 1.30]
        current_A: [0.0, 2.0,  2.0,  0.0]
