tests:
  - id: a
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    curve: a.csv
    curve: b.csv
