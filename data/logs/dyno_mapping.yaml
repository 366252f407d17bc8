# Mapping of the synthetic logs' columns to model signals (written by wedgeshift synth-log from dyno_synth.yaml).
# model value = raw x scale + offset. The sensor offsets are NOT here: a fit finds them.
time: {column: "Zeit [s]", scale: 1}
signals:
  throttle_pct: {column: "Drosselklappe [%]", scale: 1}
  engine_speed_rpm: {column: "n_Motor [1/min]", scale: 1}
  input_speed_rpm: {column: "n_Turbine [1/min]", scale: 1}
  output_speed_rpm: {column: "n_Abtrieb [1/min]", scale: 1}
  output_torque_Nm: {column: "M_Abtrieb [Nm]", scale: 1}
  CB26_F_n_N: {column: "Kraft_CB26 [kN]", scale: 1000}
