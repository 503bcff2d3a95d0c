tests:
	- name: a
