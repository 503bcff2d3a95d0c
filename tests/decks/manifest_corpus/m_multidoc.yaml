tests:
  - id: a
---
tests: []
