tests:
  - id: a
    kind: ucs
    specimen: {width: 50parsec, height: 1}
    results: {E_GPa: 5}
