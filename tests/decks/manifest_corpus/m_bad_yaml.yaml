tests: [
  - id: a
