test:
  - name: a
