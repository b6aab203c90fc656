example:
  count: 2.5
