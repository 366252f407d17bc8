# Paper scenario (a) (a_upshift_1_2_slope_a.yaml, kind: powertrain) written as a driveline
# (issue 25): the 50 % launch from rest in 1st, then the 1->2 upshift at 3.09 s, with the same
# data files. The layout is launch_50pct_driveline.yaml's (the 6T40's sets and fixed links,
# its members massless; J_e on the crank, J_t on S2, J_out = 0.05 on C1, J_v on the wheel);
# C1234 stays locked (it is in 1st and 2nd), CB1R (off-going) and CB26 (on-coming) are
# pressed by the powertrain's dual wedges with its orientations, holding current and initial
# block, and driveline.shift.calibration is the powertrain's 1->2 calibration file
# (../shifts/upshift_1_2_50pct.yaml): the powertrain's own shift sequencer drives both wedges
# (slope rule, position tracking, the phases' end conditions; docs/driveline.md).
# CB1R starts stuck (zero slip at rest, its block at -0.18 rad presses about 1.5 kN); CB26
# starts free (its block on the neutral). a_shift_only_1_2_driveline.yaml starts at 3.09 s.
name: a_upshift_1_2_slope_a_driveline
kind: driveline
t_end_s: 4.4
sample_rate_Hz: 1000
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
    - {name: CB26, a: S3, b: ground}
  locked: [C1234]
  wedge_actuators:
    - clutch: CB26
      orientation: -1          # CB26 slips backwards in 1st: Slope A in the actuator frame
      hardware: ../actuators/dual_wedge_consistent.yaml
      current: 0
    - clutch: CB1R
      orientation: 1
      hardware: ../actuators/dual_wedge_consistent.yaml
      current: -2.5            # holding current before the shift command (Slope B)
      theta_wb0_rad: -0.18     # in contact on Slope B, about 1.5 kN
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
  shift:
    oncoming: CB26
    offgoing: CB1R
    kind: upshift
    command_time_s: 3.09
    time_limit_s: 1.5
    vehicle: vehicle
    input: S2                  # the turbine (the powertrain's input_speed_rpm)
    output: C1
    calibration: ../shifts/upshift_1_2_50pct.yaml
