example:
  leaf: 0.05
  count: 4
  offset: [1, 2.5, -3]
