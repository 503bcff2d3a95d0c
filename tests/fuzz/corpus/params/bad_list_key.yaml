params:
  [a, b]: 1
