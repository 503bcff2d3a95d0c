tests:
  - id: a
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    flaw: {angle_deg: 45, length: 150mm, width: 1mm}
    curve: a.csv
