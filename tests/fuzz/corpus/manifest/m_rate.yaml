tests:
  - name: a
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    loading_rate: 2e-5/s
    curve: a.csv
  - name: b
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    loading_rate: 0.1mm/min
    curve: b.csv
