material: red sandstone
tests:
  - id: ucs_intact
    kind: ucs
    specimen: {width_mm: 50, height_mm: 100}
    flaw: none
    loading: {strain_rate_per_s: 1.0e-5}
    curve: c_curve.csv
    results:
      peak_strength_MPa: {value: 80.43, std: 2.0}
      E_GPa: {value: 5.02, std: 0.3}
      poisson_ratio: {value: 0.20, std: 0.02}
      sigma_ci_MPa: 30
  - id: ucs_30
    kind: ucs
    specimen: {width_mm: 50, height_mm: 100}
    flaw: {angle_deg: 30, length_mm: 15, width_mm: 1, mode: filled}
    results: {peak_strength_MPa: 55}
  - id: brazilian
    kind: brazilian
    specimen: {diameter_mm: 50}
    results: {tensile_strength_MPa: {value: 4.75, std: 0.3}}
