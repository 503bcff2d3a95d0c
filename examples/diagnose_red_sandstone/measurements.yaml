# Red sandstone, laboratory measurements of the reference study (shared/reference/000_3f05651276dcf7fc.txt:
# Table 1, section 2; copied from shared/data/red_sandstone/lab_properties.yaml so that this example runs on
# its own). The paper gives means only; the standard deviations below are assumed (3 specimens per flawed
# angle, typical scatter of UCS testing) and are part of this example's choices, not the paper's data.
material: red sandstone
source: Table 1 (intact properties) and the damage coefficients Kd of section 3 of the reference study
tests:
  - id: ucs_intact
    kind: ucs
    specimen: {diameter_mm: 50, height_mm: 100}     # the PFC2D model is the 50 x 100 mm section
    flaw: none
    loading: {note: "RYL-600 rheometer, axial force control 100 N/s (about 0.051 MPa/s)"}
    results:
      peak_strength_MPa: {value: 80.43, std: 4.0}
      E_GPa: {value: 5.02, std: 0.5}
      poisson_ratio: {value: 0.20, std: 0.03}
  - id: ucs_flaw0
    kind: ucs
    specimen: {diameter_mm: 50, height_mm: 100}
    flaw: {angle_deg: 0, length_mm: 15, width_mm: 1}   # open through-flaw at the centre
    results:
      peak_strength_MPa: {value: 37.56, std: 3.0}     # 80.43 x (1 - Kd), Kd = 0.533
  - id: ucs_flaw90
    kind: ucs
    specimen: {diameter_mm: 50, height_mm: 100}
    flaw: {angle_deg: 90, length_mm: 15, width_mm: 1}
    results:
      peak_strength_MPa: {value: 75.93, std: 4.0}     # 80.43 x (1 - Kd), Kd = 0.056
  - id: brazilian
    kind: brazilian
    specimen: {diameter_mm: 50}
    results:
      tensile_strength_MPa: {value: 4.75, std: 0.5}
