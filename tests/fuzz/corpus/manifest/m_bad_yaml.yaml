tests: [
  - name: a
