# Mapping of the synthetic logs' columns to model signals (written by wedgeshift synth-log from rough_synth.yaml).
# model value = raw x scale + offset. The sensor offsets are NOT here: a fit finds them.
time: {column: "t [s]", scale: 1}
signals:
  current_cmd_A: {column: "I_cmd [A]", scale: 1}
  theta_m_rad: {column: "motor_angle [rad]", scale: 1}
  F_n_N: {column: "Fn_Sensor_1 [kN]", scale: 1000}
  plate_speed_rpm: {column: "plate [rpm]", scale: 1}
