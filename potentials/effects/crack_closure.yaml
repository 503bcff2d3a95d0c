# Effect catalogue entry (format: docs/howto_effect.md).
name: crack_closure
title: Pre-existing open microcracks and pores that close under load
description: >
  Sedimentary rock holds open grain-boundary cracks and pores; under the first load they close and the
  stress-strain curve starts concave (stage 1 of the reference study, ending at the crack-closure
  stress sigma_cc), with a secant modulus below the tangent modulus. A bonded-particle packing is
  linear from the start. This effect turns a fraction of the bonded pairs into open microcracks: they
  carry nothing until their normal closure exceeds the aperture, then carry compression only.
physics: bond_style parallel ... microcracks FRACTION APERTURE (styles/bond/parallel.cpp)
parameters:
  - name: fraction
    description: fraction of the bonded pairs that are open microcracks
    default: 0.2
    off_value: 0.0
    range: [0.02, 0.6]
    log: true
    unit: ""
  - name: aperture
    description: normal closure (m) at which a microcrack closes and starts to carry compression
    default: 3.0e-7
    range: [3.0e-8, 1.0e-5]
    log: true
    unit: m
hooks:
  bond_extra: "microcracks {fraction} {aperture}"
signature:
  - {observable: cc_ratio, direction: up, note: a concave start that ends at sigma_cc}
  - {observable: E_s50, direction: down, note: the secant modulus falls below the tangent modulus}
  - {observable: peak_strain, direction: up, note: the closure strain adds to the strain at the peak}
  - {observable: E_t50, direction: down, note: fewer load-bearing bonds until they close}
separating_tests:
  - {name: lateral strain gauges, kind: ucs, base: intact, note: "the volumetric strain shows closure (compaction) distinctly from damage"}
docs: docs/effect_crack_closure.md
