tests:
  - !!map {id: !!str a, kind: ucs, specimen: {width: !!float 0.05, height: 0.1}, results: {E_GPa: !!int 5}}
