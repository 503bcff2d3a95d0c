params:
  ? {a: 1}
  : 2
