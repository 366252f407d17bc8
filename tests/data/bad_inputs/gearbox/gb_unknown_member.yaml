members:
  - {name: S1, J_kgm2: 0.0}
  - {name: R1, J_kgm2: 0.0}
  - {name: C1, J_kgm2: 0.0}
  - {name: S2, J_kgm2: 0.0}
  - {name: R2, J_kgm2: 0.0}
  - {name: C2, J_kgm2: 0.0}
  - {name: S3, J_kgm2: 0.0}
  - {name: R3, J_kgm2: 0.0}
  - {name: C3, J_kgm2: 0.0}
planetary_sets:
  - {name: PG1, K: 2.2422, sun: S1, ring: R1, carrier: C1}
  - {name: PG2, K: 2.1701, sun: S2, ring: R2, carrier: C2}
  - {name: PG3, K: 2.9370, sun: S3, ring: R3, carrier: C3}
fixed_links:
  - {a: R3, b: C1}
  - {a: C3, b: R9}
  - {a: C2, b: R1}
clutches:
  - {name: C1234, a: S1, b: case}   # brake, holds S1 (gears 1-4)
  - {name: CB1R, a: C3, b: case}    # brake, holds C3 = R2 (gears 1, R)
  - {name: CB26, a: S3, b: case}    # brake, holds S3 (gears 2, 6)
  - {name: C35R, a: S2, b: S3}      # rotating clutch, input ↔ S3 (gears 3, 5, R)
  - {name: C456, a: S2, b: C3}      # rotating clutch, input ↔ C3 = R2 (gears 4, 5, 6)
gears:
  - {name: "1", locked: [C1234, CB1R]}
  - {name: "2", locked: [C1234, CB26]}
  - {name: "3", locked: [C1234, C35R]}
  - {name: "4", locked: [C1234, C456]}
  - {name: "5", locked: [C35R, C456]}
  - {name: "6", locked: [CB26, C456]}
  - {name: R, locked: [C35R, CB1R]}
input_member: S2    # turbine shaft (A.14: θ̇_g,in = θ̇_S2)
output_member: C1   # output shaft, C1 = R3 (A.14: θ̇_g,out = θ̇_C1)
