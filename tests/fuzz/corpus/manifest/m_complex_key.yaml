tests:
  - ? [name]
    : a
