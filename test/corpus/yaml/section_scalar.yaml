example: 3
