tests:
	- id: a
