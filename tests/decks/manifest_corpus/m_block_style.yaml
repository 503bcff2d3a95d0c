tests:
- id: a
  kind: ucs
  specimen:
    width: 5cm
    height: 10cm
  flaw:
    angle_deg: 90
    length: 1.5cm
    width: 1mm
  results:
    peak_strength_MPa: 60
