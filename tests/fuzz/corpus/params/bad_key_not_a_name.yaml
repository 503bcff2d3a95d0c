params:
  "bad name": 1
