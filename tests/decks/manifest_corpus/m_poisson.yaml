tests:
  - id: a
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    results: {poisson_ratio: 0.7}
