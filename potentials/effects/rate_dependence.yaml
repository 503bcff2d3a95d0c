# Effect catalogue entry (format: docs/howto_effect.md).
name: rate_dependence
title: Loading-rate dependent bond strength
description: >
  Rock strength grows with the loading rate (subcritical crack growth, stress corrosion: a few per cent
  per decade of strain rate). The bonds' strengths are multiplied by 1 + C ln(max(1, eps_dot/RATE0)),
  eps_dot the bond's normal strain rate. It is invisible in tests at a single rate, where it only shifts
  the strength (which the base calibration absorbs): it needs tests at two or more loading rates.
physics: bond_style parallel ... rate C RATE0 (styles/bond/parallel.cpp)
parameters:
  - name: c
    description: strength increase per e-fold of the bond strain rate above RATE0
    default: 0.05
    off_value: 0.0
    range: [0.005, 0.5]
    log: true
    unit: ""
  - name: rate0
    description: threshold bond strain rate (1/s) below which the strength is the static one
    default: 1.0
    range: [0.01, 100.0]
    log: true
    fit: false        # trades off against the base strength in any set of tests; held at its default
    unit: 1/s
hooks:
  bond_extra: "rate {c} {rate0}"
signature:
  - {observable: peak_strength, direction: up, note: higher at the faster rate - the difference between rates is the signature}
  - {observable: tensile_strength, direction: up, note: likewise}
separating_tests:
  - {name: second loading rate (10x faster), kind: ucs, base: intact, change: {strain_rate_factor: 10}, note: "only rate dependence makes the strength depend on the loading rate"}
docs: docs/effect_rate_dependence.md
