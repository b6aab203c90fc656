example:
  leaf: .inf
