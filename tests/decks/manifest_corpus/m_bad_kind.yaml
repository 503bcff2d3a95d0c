tests:
  - id: a
    kind: triaxial
