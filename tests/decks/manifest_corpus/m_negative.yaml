tests:
  - id: a
    kind: ucs
    specimen: {width: -50mm, height: 100mm}
    results: {E_GPa: 5}
