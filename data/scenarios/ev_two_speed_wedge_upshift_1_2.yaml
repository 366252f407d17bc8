# The second transmission (issue 25) with dual wedges: ev_two_speed_upshift_1_2.yaml (the
# two-speed EV gearbox, its prescribed force ramps) with the powertrain's dual-wedge actuator
# (../actuators/dual_wedge_consistent.yaml) on both clutches and a shift calibration for the
# powertrain's own shift sequencer (../shifts/ev_two_speed_upshift_1_2.yaml: the slope rule,
# position tracking, the phases' end conditions; docs/driveline.md).
#   motor ═ sun ─┐                  1st: brake B1 holds the ring, ω_sun = (1 + K) ω_carrier
#                P1 (K = 2) ─ carrier (gearbox output) ─k_v,c_v─ wheel ← road load
#   B1: ring ┤case                  2nd: clutch C2 locks sun to carrier, 1 : 1
#   C2: sun ─ carrier
# A wedge's clutch data is its clutch's friction (law hybrid, μ_s 0.14, μ_k 0.12, cgeo =
# N R_cp = 0.84 m). B1 starts stuck, its block at −0.23 rad on Slope B (2670 N, held by
# −2.5 A before the command); C2 starts free, its block on the neutral. The command at 0.2 s;
# C2 locks at 0.403 s (2nd). Checked by tests/io/driveline_ev_wedge_test.cc; optimised by
# ../optim/ev_two_speed_upshift_1_2.yaml, studied by ../studies/ev_two_speed_c2_force.yaml.
name: ev_two_speed_wedge_upshift_1_2
kind: driveline
t_end_s: 1.1                    # room for the metric window of a late lock (lock + 0.3 s)
sample_rate_Hz: 1000
solver: {rtol: 1.0e-8, atol: 1.0e-10}
driveline:
  members:
    - {name: motor, J_kgm2: 0.04, w0_rad_s: 308.1210191082803}
    - {name: sun, J_kgm2: 0.002, w0_rad_s: 308.1210191082803}
    - {name: ring, J_kgm2: 0.006, w0_rad_s: 0}
    - {name: carrier, J_kgm2: 0.015, w0_rad_s: 102.70700636942675}
    - {name: wheel, J_kgm2: 0, w0_rad_s: 102.70700636942675}
  gears:
    - {name: input, a: motor, b: sun, ratio: 1}        # the motor shaft is the sun's
  planetary_sets:
    - {name: P1, K: 2, sun: sun, ring: ring, carrier: carrier}
  clutches:
    - {name: B1, a: ring, b: ground}
    - {name: C2, a: sun, b: carrier}
  wedge_actuators:
    - clutch: B1
      orientation: 1             # ring speed positive after the release
      hardware: ../actuators/dual_wedge_consistent.yaml
      current: -2.5              # holding current before the command (Slope B)
      theta_wb0_rad: -0.23       # in contact on Slope B, 2670 N (1st needs 2040 N)
    - clutch: C2
      orientation: 1             # slip sun − carrier = +205 rad/s in 1st: Slope A
      hardware: ../actuators/dual_wedge_consistent.yaml
      current: 0                 # on the neutral until the command
  torques:
    - {member: motor, torque: {kind: step, height_Nm: 120, start_time_s: 0}}
  vehicles:
    - {name: vehicle, output: carrier, member: wheel, data: ../vehicle/table2.yaml}
  # The shift: the sequencer's calibration, and the shift.* metrics over [0.2 s, C2's lock
  # + 0.3 s] (docs/driveline.md).
  shift:
    oncoming: C2
    offgoing: B1
    command_time_s: 0.2
    vehicle: vehicle            # its shaft torque T_v is the output torque
    input: motor
    output: carrier
    time_limit_s: 0.4           # shift.completed: C2 locked within 0.4 s of the command
    calibration: ../shifts/ev_two_speed_upshift_1_2.yaml
