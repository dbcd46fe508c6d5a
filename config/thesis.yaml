# The thesis variant of every stage where an improved default exists (see README, Accuracy).
tracker_method: 0
# the thesis's closing element W_m
morph_size: 5
# flow segments merged by the distance of their maximal balls, reduced to k = 6
merge_rule: 0
num_segments: 6
box_model: 0
label_parts: false
carve_torso: false
# one person: the largest connected component
max_figures: 1
