example:
  offset: [1, .nan, 3]
