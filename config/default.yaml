# Default parameters of the torso_tracker nodelet (same as cfg/TorsoTracker.cfg).
# Thesis section 4.5:
sigma: 1.5
window_size: 7
morph_size: 5
threshold: 80
tolerance: 1.0
# Added by the segmentation and tracking stages:
preprocess_mode: 0     # 0 Contour, 1 ThesisDoG
dog_delta: 0.5
min_figure_area: 60.0
sample_spacing: 3.0
contour_smoothing: 1.0
num_segments: 6
merge_rule: 2          # 0 BallDistance (the thesis), 1 Persistence, 2 Narrowing (not the thesis)
merge_ratio: 1.05
persistence_ratio: 1.5
min_area_fraction: 0.01
neck_ratio: 0.6
limb_width: 0.85
limb_elongation: 1.5
min_part_fraction: 0.02
hip_height: 0.45
use_matching: true
hausdorff_fraction: 0.8
search_radius: 12
accept_distance: 1.0
max_match_distance: 4.0
drift_correction: true
regression: true
max_missed_frames: 10
tracker_method: 1      # 0 Thesis (window-weighted box, eq. 3.7), 1 Improved (body-proportion box)
box_model: 1           # 0 Bounding (thesis), 1 Equivalent rectangle
torso_top: 0.18
torso_bottom: 0.49
torso_half_width: 1.05
head_band: 0.5
run_weight: 0.7     # was 0.5/0.7: sides closer to the median run, the torso without the arms (held-out seeds agree)
run_quantile: 0.55
# thesis 6.1: label head, arms, legs
label_parts: true
part_window: 7
part_tolerance: 2.0
# thesis 6.3.1: several people, one track per connected component
max_figures: 12          # a crowd (was 4)
min_figure_fraction: 0.0 # was 0.25 of the largest blob: dropped far people beside near ones
min_image_fraction: 0.001 # of the image's pixels: 442 px at 768x576 (a person 60 px tall seen from the side; 0.002 dropped them)
max_bridge: 0.2
gate_distance: 0.5
gate_area_ratio: 3.0
merge_area_ratio: 1.4
hold_frames: 30
confirm_frames: 3
# ROS layer (read once at start):
queue_size: 1
lazy: true
