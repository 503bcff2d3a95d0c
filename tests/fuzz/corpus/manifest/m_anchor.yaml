defaults: &d {kind: ucs, specimen: {width: 50mm, height: 100mm}}
tests:
  - <<: *d
    name: a
    results: {E_GPa: 5}
