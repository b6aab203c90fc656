example:
	leaf: 0.05
