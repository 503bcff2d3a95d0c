# Effect catalogue entry (format: docs/howto_effect.md).
name: platen_friction
title: Friction between the loading platens and the specimen ends (end restraint)
description: >
  The base model loads the specimen between frictionless platens (PFC's walls; a lubricated test).
  Steel platens on rock have a friction coefficient of 0.1-0.5: the ends cannot expand laterally, a
  triaxial zone forms under each platen, the strength and the apparent peak strain rise and the failure
  turns from axial splitting into cones and shear bands. The effect is strongest on short specimens
  (height/width near 1) and vanishes on slender ones.
physics: fix wall_move ... friction MU (styles/fix/wall_move.cpp)
parameters:
  - name: mu
    description: platen-specimen friction coefficient
    default: 0.3
    off_value: 0.0
    range: [0.0, 1.0]
    log: false
    unit: ""
hooks:
  wall_extra: "friction {mu}"
signature:
  - {observable: peak_strength, direction: up, note: end restraint confines the specimen ends}
  - {observable: poisson, direction: down, note: restrained ends bulge less}
  - {observable: post80_strain, direction: up, note: cones and shear bands soften more gradually than axial splitting}
separating_tests:
  - {name: short specimen (height = width), kind: ucs, base: intact, change: {height: width}, note: "end restraint raises the strength of a short specimen much more than that of a slender one"}
  - {name: brazilian test, kind: brazilian, base: any, note: "platen friction hardly changes the tensile strength of a disc"}
docs: docs/effect_platen_friction.md
