params: [1, 2]
