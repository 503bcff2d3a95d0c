tests:
  - id: a
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    loading: {strain_rate_per_s: 2e-5/s}
    curve: a.csv
  - id: b
    kind: ucs
    specimen: {width: 50mm, height: 100mm}
    loading: {platen_speed_m_s: 0.1mm/min}
    curve: b.csv
