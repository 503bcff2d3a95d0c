# Effect catalogue entry (format: docs/howto_effect.md). Read by `cleave diagnose` and `cleave calibrate`.
name: strength_heterogeneity
title: Weibull spread of the bond strengths
description: >
  Rock is a heterogeneous aggregate: grain contacts and cement differ widely in strength. The base model
  draws the parallel-bond strengths from a narrow normal distribution (the parameter set's std, 10 % of
  the mean for red sandstone). This effect draws them from a Weibull distribution of shape M with the
  same mean: a small M gives a long weak tail, so microcracks start at a lower fraction of the peak,
  damage spreads before the peak (a rounder peak, a larger peak strain) and the strength falls.
physics: bond_style parallel ... distribution weibull weibull_shape M (styles/bond/parallel.cpp)
parameters:
  - name: weibull_shape
    description: Weibull shape (modulus) M of the tensile and shear bond strengths; smaller = wider spread
    default: 5.0
    off_value: 12.0          # coefficient of variation 0.10: the base model's normal spread of std/mean = 0.1
    range: [1.5, 20.0]
    log: true
    unit: ""
hooks:
  bond_extra: "distribution weibull weibull_shape {weibull_shape}"
signature:
  - {observable: ci_ratio, direction: down, note: weak bonds break early - cracking (acoustic emission) starts at a lower fraction of the peak}
  - {observable: E_s50, direction: down, note: early damage softens the pre-peak}
  - {observable: peak_strength, direction: down, note: the weak tail lowers the strength at a given mean bond strength (absorbed by the base calibration)}
  - {observable: tensile_strength, direction: down, note: a Brazilian disc fails from its weakest bonds}
  - {observable: post80_strain, direction: up, note: damage spread before the peak, a less sudden post-peak}
separating_tests:
  - {name: brazilian test, kind: brazilian, base: any, note: "the weak tail lowers the tensile strength more than the compressive"}
  - {name: flaw at 45 degrees, kind: ucs, base: flawed, change: {flaw_angle: 45}, note: "a flawed specimen fails from the flaw tips, where the local strength spread matters"}
docs: docs/effect_strength_heterogeneity.md
