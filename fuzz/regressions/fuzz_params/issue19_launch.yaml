sigma: abc
threshold: 300
num_segments: 2.5
max_figures: -4
no_such: 1
run_quantile: .nan
