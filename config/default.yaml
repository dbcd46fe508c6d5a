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
merge_rule: 0          # 0 BallDistance, 1 Persistence
merge_ratio: 1.05
persistence_ratio: 1.5
min_area_fraction: 0.01
use_matching: true
hausdorff_fraction: 0.8
search_radius: 12
accept_distance: 1.0
max_match_distance: 4.0
drift_correction: true
regression: true
max_missed_frames: 10
# ROS layer (read once at start):
queue_size: 1
lazy: true
