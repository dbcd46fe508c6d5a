# Issue 19's first report: one NaN must not drop the good value beside it.
sigma: .nan
max_figures: 1
