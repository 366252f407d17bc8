# Mapping of the synthetic logs' columns to model signals (written by wedgeshift synth-log from bench_synth.yaml).
# model value = raw x scale + offset. The sensor offsets are NOT here: a fit finds them.
time: {column: "Zeit [ms]", scale: 0.001}
signals:
  current_cmd_A: {column: "I_soll [mA]", scale: 0.001}
  theta_m_rad: {column: "Motorwinkel [deg]", scale: 0.017453292519943295}
  F_n_N: {column: "Kraft [kN]", scale: 1000}
  plate_speed_rpm: {column: "n_Platte [1/min]", scale: 1}
