example:
  leaf: 1e999
