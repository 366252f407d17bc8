name: x
kind: bench
t_end_s: 0.01
bench: &b
  orientation: 1
solver: *b
