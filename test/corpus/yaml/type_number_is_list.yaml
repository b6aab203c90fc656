example:
  leaf: [1, 2]
