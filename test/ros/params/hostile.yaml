# Every kind of bad value of issue 19 next to good ones: the bad are rejected alone, the good applied.
sigma: abc
threshold: 300
num_segments: 2.5
max_figures: -4
no_such_parameter: 1
run_quantile: .nan
torso_top: 0.7          # not above torso_bottom (0.48): both kept
max_missed_frames: 5    # good
hold_frames: 12         # good
