base: no_such.yaml
