tests:
  - id: a
    kind: ucs
    specimen: {width: 2026-13-45, height: 1}
    results: {E_GPa: 5}
