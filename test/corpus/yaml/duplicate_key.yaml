example:
  leaf: 0.05
  leaf: 0.5
