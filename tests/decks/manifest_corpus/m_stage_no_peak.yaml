tests:
  - id: a
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    results: {E_GPa: 5, sigma_ci_MPa: 30}
  - id: b
    kind: ucs
    specimen: {width: 50mm, width_mm: 50, height: 100mm}
    results: {E_GPa: 5}
