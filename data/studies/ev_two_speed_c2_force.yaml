# The second transmission's shift studied (issue 25): the two-speed EV gearbox's 1->2 with
# dual wedges on both clutches (../scenarios/ev_two_speed_wedge_upshift_1_2.yaml; the shift
# sequencer drives them, ../shifts/ev_two_speed_upshift_1_2.yaml) over the on-coming clutch
# C2's desired normal force at the end of the inertia phase and the motor torque. C2's lock time is the shift time; its friction work, the
# peak output-shaft torque and the scenario's shift metrics (driveline.shift: the jerk, the
# output torque's dip) what the shift costs. The same shift optimised:
# ../optim/ev_two_speed_upshift_1_2.yaml (`wedgeshift optimise`, docs/driveline.md).
name: ev_two_speed_c2_force
scenarios:
  - label: ev12
    file: ../scenarios/ev_two_speed_wedge_upshift_1_2.yaml
variables:
  - name: C2_inertia_F_n_N
    path: driveline.shift.calibration.phases.inertia.oncoming_force.F_n_N[1]  # 3000 shipped
    range: {min: 1500, max: 5000}
  - name: motor_torque_Nm
    path: driveline.torques[0].torque.height_Nm       # 120 shipped
    range: {min: 80, max: 160}
sampler: {kind: full_factorial, grid_levels: 5}
outputs:
  - clutch.C2.lock_time_s
  - clutch.C2.friction_work_J
  - max.vehicle_shaft_torque_Nm
  - shift.jerk_rms_m_s3
  - shift.output_torque_dip_Nm
  - driveline.energy_balance_residual_J
objectives:
  - {output: ev12.clutch.C2.lock_time_s, sense: min}
  - {output: ev12.clutch.C2.friction_work_J, sense: min}
