%YAML:1.0
---
# Calibrated confidence of the torso box (issue 14): p = sigmoid(bias + sum weights * (x - mean) / scale).
# Written by scripts/fit_confidence; rebuild to compile it in as the default.
description: "logistic, L2 1, fitted by scripts/fit_confidence on 6128 figure boxes of training seeds 1-4 (60 frames a sequence, corrupt standard) on 2026-12-16"
names: [ "area_confidence", "source_init", "source_largest", "source_combined", "source_matched", "source_held", "state_held", "state_occluded", "matched", "match_distance", "segment_iou", "segments", "head_above", "legs_below", "has_previous", "previous_iou", "figure_height", "figure_size", "figure_fill", "figure_aspect", "border_sides", "box_outside", "age", "confirmed", "ball_ratio", "box_height_ratio", "box_aspect", "missed" ]
mean: [ 0.46318979, 0.109986945, 0.342362924, 0.107865535, 0.366351175, 0.0192558747, 0.0306788512, 0.0234986945, 0.792754569, 0.426976277, 0.452155842, 0.683801177, 0.649151436, 0.708224543, 0.91595953, 0.736560663, 0.532329073, 0.197756674, 0.448298255, 0.600547414, 0.0365127285, 0.012751508, 0.719310267, 0.900293734, 0.154584604, 0.296890352, 8.72641602e-05, 0.0178361615 ]
scale: [ 0.316610276, 0.312873484, 0.474500319, 0.310210512, 0.481807007, 0.137423018, 0.172446105, 0.151481041, 0.405332903, 0.336072296, 0.235666933, 0.369251796, 0.477235633, 0.45457952, 0.277448499, 0.292950315, 0.234460849, 0.082928316, 0.193480092, 0.725417799, 0.0960357998, 0.110776988, 0.355844905, 0.299607955, 0.108519013, 0.0227928912, 0.701855262, 0.0988258397 ]
weights: [ -0.181469611, -0.211125478, 0.148338299, -0.0549872367, 0.00178798593, -0.0617440701, -0.681496502, 0.910157611, 0.10591561, 0.285175225, 1.1059785, 0.856589477, 0.527455516, 1.20637468, -0.359319073, 0.61762104, 2.87177975, 0.27680855, -1.29870219, 1.97281479, -0.111313863, -0.0281110934, -0.291779799, -0.212641486, 1.10855406, 0.437568888, 0.65420966, -0.874164195 ]
bias: 0.10571995
