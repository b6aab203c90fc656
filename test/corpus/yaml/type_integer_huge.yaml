example:
  count: 99999999999
