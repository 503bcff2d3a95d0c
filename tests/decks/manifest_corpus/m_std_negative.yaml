tests:
  - id: a
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    results: {peak_strength_MPa: {value: 80, std: -2}}
