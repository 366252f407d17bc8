# The 50 % launch from rest in 1st (launch_50pct.yaml, kind: powertrain) written as a
# driveline (issue 25): the same data files, assembled from the driveline's elements.
#   crank ─[converter tc]─ S2 (turbine, gearbox input) ─ 6T40 sets ─ C1 (output) ─k_v,c_v─ wheel
# The gearbox is data/gearbox/6t40.yaml's, element for element: its three simple sets, its
# fixed links as 1 : 1 gears, its members massless (J_kgm2 0); 1st gear is C1234 + CB1R,
# locked as the powertrain's `locked` does. The other three clutches are free without an
# actuator and are left out. Inertias: J_e (engine data) on the crank, J_t (converter data)
# on S2, J_out = 0.05 (the powertrain's default) on C1, J_v (vehicle data) on the wheel.
# tests/io/driveline_powertrain_test.cc runs both files and compares them.
name: launch_50pct_driveline
kind: driveline
t_end_s: 3.09
sample_rate_Hz: 500
driveline:
  members:
    - {name: crank, J_kgm2: 0, w0_rad_s: 83.77580409572781}   # 800 rpm
    - {name: S1, J_kgm2: 0}
    - {name: R1, J_kgm2: 0}
    - {name: C1, J_kgm2: 0.05}                                # output (J_out_kgm2)
    - {name: S2, J_kgm2: 0}                                   # input (turbine)
    - {name: R2, J_kgm2: 0}
    - {name: C2, J_kgm2: 0}
    - {name: S3, J_kgm2: 0}
    - {name: R3, J_kgm2: 0}
    - {name: C3, J_kgm2: 0}
    - {name: wheel, J_kgm2: 0}
  planetary_sets:                       # data/gearbox/6t40.yaml
    - {name: PG1, K: 2.2422, sun: S1, ring: R1, carrier: C1}
    - {name: PG2, K: 2.1701, sun: S2, ring: R2, carrier: C2}
    - {name: PG3, K: 2.9370, sun: S3, ring: R3, carrier: C3}
  gears:                                # the fixed links R3–C1, C3–R2, C2–R1
    - {name: R3_C1, a: R3, b: C1, ratio: 1}
    - {name: C3_R2, a: C3, b: R2, ratio: 1}
    - {name: C2_R1, a: C2, b: R1, ratio: 1}
  clutches:
    - {name: C1234, a: S1, b: ground}
    - {name: CB1R, a: C3, b: ground}
  locked: [C1234, CB1R]
  engines:
    - name: engine
      member: crank
      data: ../engine/gasoline_2p4l.yaml
      throttle:
        time_s:       [0.0, 0.1]
        throttle_pct: [0,   50]
  converters:
    - {name: tc, pump: crank, turbine: S2, data: ../converter/converter_k15.yaml}
  vehicles:
    - {name: vehicle, output: C1, member: wheel, data: ../vehicle/table2.yaml}
