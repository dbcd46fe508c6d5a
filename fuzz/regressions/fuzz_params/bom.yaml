sigma: 2.5
