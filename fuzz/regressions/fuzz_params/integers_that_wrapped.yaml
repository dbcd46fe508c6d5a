threshold: 4294967496
window_size: 4294967297
num_segments: 2147483648
