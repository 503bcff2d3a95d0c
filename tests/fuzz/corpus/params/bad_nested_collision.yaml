params:
  pb:
    emod: 35GPa
  pb_emod: 30GPa
