sigma: 2.0
threshold: 90
sigma: 3.0
