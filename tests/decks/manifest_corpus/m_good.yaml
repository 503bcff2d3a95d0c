material: red sandstone
source: lab, 2026
tests:
  - id: ucs_intact
    kind: ucs
    specimen: {width: 50mm, height: 100mm, thickness: 50mm}
    flaw: none
    loading: {strain_rate_per_s: 1e-5}
    results:
      peak_strength_MPa: {value: 80.43, std: 2.0}
      E_GPa: {value: 5.02, std: 0.3, method: tangent}
      poisson_ratio: {value: 0.20, std: 0.02}
  - id: ucs_45
    kind: ucs
    specimen: {width: 0.05, height: 100mm}
    flaw: {angle_deg: 45, length: 15mm, width: 1mm}
    loading: {platen_speed_m_s: 0.05e-3}
    curve: c_crlf.csv
  - id: brazilian
    kind: brazilian
    specimen: {diameter_mm: 50, thickness_mm: 25}
    loading: {strain_rate_per_s: 1.0e-5}
    results: {tensile_strength_MPa: {value: 4.75, std: 0.3}}
