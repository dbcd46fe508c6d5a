a: &x 1
sigma: *x
threshold: !!int 90
history: !!float 3
