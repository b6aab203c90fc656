example: {}
other: {anything: 1}
