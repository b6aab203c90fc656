example:
  leaf: fast
