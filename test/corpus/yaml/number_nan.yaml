example:
  leaf: .nan
