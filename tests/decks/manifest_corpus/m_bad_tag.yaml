tests:
  - id: a
    kind: ucs
    specimen: !!seq {width: 50mm, height: 100mm}
    results: {E_GPa: !!int abc}
