test:
  - id: a
