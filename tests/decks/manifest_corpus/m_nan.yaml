tests:
  - id: a
    kind: ucs
    specimen: {width: .nan, height: .inf}
    results: {E_GPa: .nan}
