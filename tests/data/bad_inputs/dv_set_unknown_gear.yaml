base: sc_ok_shift.yaml
set:
  powertrain.shift.to_gear: "9"
