# Effect catalogue entry (format: docs/howto_effect.md).
name: rolling_resistance
title: Rolling resistance at contacts (moment transfer, grain interlock)
description: >
  Round DEM particles roll too easily once their bonds break: a bonded-disk model reaches a ratio of
  compressive to tensile strength of only 4-8 against 10-20 for rock, and its post-peak is too ductile.
  Real grains are angular and interlock. The rolling-resistance linear model (PFC's rrlinear) adds a
  rolling spring kr = ks Rbar^2 at every contact, with a limit moment MU_R Rbar Fn: moment transfer
  after bond failure raises the compressive strength (and the UCS/tensile ratio) and changes the post-peak,
  while the tensile strength, set by bond breakage under tension, moves little.
physics: contact_style linear ... rolling MU_R (styles/contact/linear.cpp)
parameters:
  - name: mu_r
    description: rolling-resistance coefficient MU_R (limit moment MU_R Rbar Fn)
    default: 0.1
    off_value: 0.0
    range: [0.01, 1.0]
    log: true
    unit: ""
hooks:
  contact_extra: "rolling {mu_r}"
signature:
  - {observable: peak_strength, direction: up, note: broken-bond fragments resist rolling}
  - {observable: tensile_strength, direction: none, note: tension is carried by bonds, hardly changed}
  - {observable: post80_strain, direction: up, note: a less sudden post-peak}
  - {observable: cd_ratio, direction: up, note: stable crack growth lasts longer}
separating_tests:
  - {name: brazilian test, kind: brazilian, base: any, note: "rolling resistance raises the compressive strength but hardly the tensile one"}
  - {name: short specimen (height = width), kind: ucs, base: intact, change: {height: width}, note: "tells rolling resistance (no size effect) from end restraint (strong on short specimens)"}
docs: docs/effect_rolling_resistance.md
