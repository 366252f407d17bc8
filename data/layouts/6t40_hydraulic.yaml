# Actuator layout: the hydraulic baseline (paper Figs 11-13, 3.a-3.d): a piston
# (data/actuators/hydraulic_6t40.yaml, F_n = A_p p - F_return) on every shifting clutch of the
# 6T40, for comparison with 6t40_wedge.yaml. docs/scripts/gen_all_shifts.py writes a
# hydraulic variant of each shift scenario from it (data/scenarios/all_shifts/hydraulic/), the
# pressures following the same desired F_n through p = (F_n + F_return)/A_p.
name: 6t40_hydraulic
kind: hydraulic
actuators:
  - {clutch: C1234, hardware: ../actuators/hydraulic_6t40.yaml}
  - {clutch: CB1R, hardware: ../actuators/hydraulic_6t40.yaml}
  - {clutch: CB26, hardware: ../actuators/hydraulic_6t40.yaml}
  - {clutch: C35R, hardware: ../actuators/hydraulic_6t40.yaml}
  - {clutch: C456, hardware: ../actuators/hydraulic_6t40.yaml}
