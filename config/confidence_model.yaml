%YAML:1.0
---
# bootstrap model (no weights fitted yet): p = 0.5 everywhere
description: "bootstrap: not fitted"
names: [ "area_confidence", "source_init", "source_largest", "source_combined", "source_matched", "source_held", "state_held", "state_occluded", "matched", "match_distance", "segment_iou", "segments", "head_above", "legs_below", "has_previous", "previous_iou", "figure_height", "figure_size", "figure_fill", "figure_aspect", "border_sides", "box_outside", "age", "confirmed", "ball_ratio", "box_height_ratio", "box_aspect", "missed" ]
mean: [ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 ]
scale: [ 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0 ]
weights: [ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 ]
bias: 0.0
