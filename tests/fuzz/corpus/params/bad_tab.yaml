params:
	pb_emod: 35GPa
