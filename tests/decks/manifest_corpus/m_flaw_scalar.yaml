tests:
  - id: a
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    flaw: yes
    curve: a.csv
