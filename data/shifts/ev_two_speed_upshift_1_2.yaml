# The two-speed EV gearbox's power-on 1->2 (../scenarios/ev_two_speed_wedge_upshift_1_2.yaml,
# a driveline, issue 25): on-coming C2 (sun-carrier clutch, Slope A by the §4.1 rule: its
# slip in 1st is +205 rad/s), off-going B1 (ring brake, held on Slope B in 1st). The
# powertrain's shift sequencer drives both dual wedges (driveline.shift.calibration,
# docs/driveline.md); position tracking (control: position, the default gains): per phase a
# desired F_n, the PI gives the motor current (the paper's way of calibrating currents, §4).
# Open-loop currents (control: current) were tried first: the released B1 block, with no
# current holding it, coasts through the neutral onto Slope A and re-engages B1 (four times
# in one 0.6 s run); tracking parks it at -1300 N (clearance) instead.
# The levels: B1 carries the ring's 1st-gear reaction K · 120 = 240 N·m, which needs
# F_n ≥ 240 / (μ_s N R_cp) = 2040 N (0.14 · 8 · 0.105); it starts at 2670 N (θ_wb0 −0.23 rad)
# and is asked for 2600 → 2400 N in the fill. C2 carries the motor's 120 N·m in 2nd
# (≥ 1020 N) and about twice that to pull the motor down to the carrier's speed. The torque
# phase ends on B1's torque at zero, the inertia phase on C2's slip below 100 rpm.
# Optimised by ../optim/ev_two_speed_upshift_1_2.yaml, studied by
# ../studies/ev_two_speed_c2_force.yaml.
name: ev_two_speed_upshift_1_2
kind: upshift
from_gear: "1"
to_gear: "2"
command_time_s: 0.2
time_limit_s: 0.4
slip_threshold_rpm: 100
control: position
phases:
  - name: fill
    duration_s: 0.04
    oncoming_force: {time_s: [0, 0.04], F_n_N: [400, 400]}
    offgoing_force: {time_s: [0, 0.04], F_n_N: [2600, 2400]}
  - name: torque
    duration_s: 0.15
    end_when: offgoing_torque_zero
    oncoming_force: {time_s: [0, 0.08], F_n_N: [400, 2500]}
    offgoing_force: {time_s: [0, 0.08], F_n_N: [2400, -1300]}
  - name: inertia
    duration_s: 0.30
    end_when: oncoming_slip_below
    oncoming_force: {time_s: [0, 0.3], F_n_N: [2500, 3000]}
    offgoing_force: -1300
  - name: end
    duration_s: 0.10
    oncoming_force: {time_s: [0, 0.05, 0.1], F_n_N: [3000, 5000, 5000]}
    offgoing_force: -1300
