params:
  density: &d 2400
  rmin: *d
  bad: *nope
