tests:
  - id: a
    kind: ucs
