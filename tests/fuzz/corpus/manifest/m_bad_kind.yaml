tests:
  - name: a
    kind: triaxial
