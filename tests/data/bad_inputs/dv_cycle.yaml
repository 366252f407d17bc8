base: dv_cycle.yaml
