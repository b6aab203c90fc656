example:
  offset: [a, b, c]
