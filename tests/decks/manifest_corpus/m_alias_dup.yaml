tests:
  - &t {id: a, kind: brazilian, specimen: {diameter: 50mm}, results: {tensile_strength_MPa: 4}}
  - *t
