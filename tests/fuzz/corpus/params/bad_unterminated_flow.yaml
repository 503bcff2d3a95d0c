params:
  pb_emod: [35GPa, 2
  gap: 1
