material: grès rouge
tests:
  - id: a
