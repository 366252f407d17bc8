name: upshift_1_2_50pct
kind: upshift_fast
from_gear: "1"
to_gear: "2"
command_time_s: 3.09
time_limit_s: 1.5
slip_threshold_rpm: 80
lock_slip_rpm: 2
control: position
tracking: {Kp_A_per_rad: 0.5, Ki_A_per_rad_s: 5.0, Kd_A_s_per_rad: 0.012}
phases:
  - name: fill
    duration_s: 0.10
    oncoming_force: {time_s: [0, 0.08, 0.10], F_n_N: [-200, 0, 100]}
    offgoing_force: {time_s: [0, 0.10], F_n_N: [2000, 1700]}
    oncoming_pressure: {time_s: [0, 0.04, 0.05, 0.10], pressure_bar: [3.0, 3.0, 1.1, 1.1]}
    offgoing_pressure: {time_s: [0, 0.10], pressure_bar: [5.0, 4.0]}
  - name: torque
    duration_s: 0.15
    end_when: offgoing_torque_zero
    oncoming_force: {time_s: [0, 0.15], F_n_N: [100, 700]}
    offgoing_force: {time_s: [0, 0.15], F_n_N: [1700, -1300]}
    oncoming_pressure: {time_s: [0, 0.15], pressure_bar: [1.1, 2.2]}
    offgoing_pressure: {time_s: [0, 0.15], pressure_bar: [4.0, 0.0]}
  - name: inertia
    duration_s: 0.60
    end_when: oncoming_slip_below
    oncoming_force: {time_s: [0, 0.05, 0.6], F_n_N: [700, 1200, 1500]}
    offgoing_force: -1300
    oncoming_pressure: {time_s: [0, 0.05, 0.6], pressure_bar: [2.2, 3.1, 3.6]}
    offgoing_pressure: 0
  - name: end
    duration_s: 0.25
    oncoming_force: {time_s: [0, 0.12, 0.25], F_n_N: [1500, 3300, 3300]}
    offgoing_force: -1300
    oncoming_pressure: {time_s: [0, 0.12, 0.25], pressure_bar: [3.6, 6.9, 6.9]}
    offgoing_pressure: 0
