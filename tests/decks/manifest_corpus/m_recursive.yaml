tests: &t
  - id: a
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    vars: *t
    results: {E_GPa: 5}
