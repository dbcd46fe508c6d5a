# The thesis variant of every stage where an improved default exists (see README, Accuracy).
tracker_method: 0
box_model: 0
label_parts: false
# one person: the largest connected component
max_figures: 1
