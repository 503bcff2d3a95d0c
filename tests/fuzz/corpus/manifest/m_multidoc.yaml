tests:
  - name: a
---
tests: []
