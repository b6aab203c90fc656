example: [1, 2
