# Effect catalogue entry (format: docs/howto_effect.md).
name: flaw_filling
title: A flaw filled with weak bonded material instead of an open slot
description: >
  A sawn or natural flaw is rarely a clean open slot: gouge, cement or debris fill it and carry load.
  The base model deletes the particles inside the flaw (an open flaw, as the reference study's PFC2D
  model). This effect keeps them and weakens the bonds of every particle inside the flaw region: strength
  x F and stiffness x G. A filled flaw concentrates less stress at its tips, so flawed specimens are
  stronger and stiffer than with an open flaw, most at low dip angles, while intact specimens are untouched.
physics: template flaw_mode filled -> bond_modify flaw strength F stiffness G (src/commands/bond_modify.cpp)
parameters:
  - name: fill_strength
    description: factor F on the strengths of the bonds in the flaw
    default: 0.2
    off_value: 0.0
    range: [0.01, 1.0]
    log: true
    unit: ""
  - name: fill_stiffness
    description: factor G on the stiffness of the bonds in the flaw
    default: 0.5
    range: [0.05, 1.0]
    log: true
    unit: ""
hooks:
  flaw_mode: filled
  fill_strength: "{fill_strength}"
  fill_stiffness: "{fill_stiffness}"
requires: {flaw: true}
signature:
  - {observable: peak_strength, direction: up, note: flawed specimens only - a filled flaw is a milder stress raiser}
  - {observable: E_t50, direction: up, note: flawed specimens only}
separating_tests:
  - {name: flaw at 0 degrees, kind: ucs, base: flawed, change: {flaw_angle: 0}, note: "filling matters most for a flaw across the load"}
  - {name: flaw at 90 degrees, kind: ucs, base: flawed, change: {flaw_angle: 90}, note: "a flaw along the load hardly weakens, open or filled"}
docs: docs/effect_flaw_filling.md
