tests:
  - &d {id: a, kind: ucs, specimen: {width: 50mm, height: 100mm}, results: {E_GPa: 5}}
  - <<: *d
    id: b
