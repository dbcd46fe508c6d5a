# The torso in 3-D on the depth path (launch/depth_pipeline.launch's torso_position, track_bag --depth-topic):
# the keys of cfg/TorsoPosition.cfg that differ there; every other key keeps its cfg default.
# centre_row is a row of the tracker's box, and config/depth.yaml raises and shortens that box (torso_top 0.14,
# torso_bottom 0.47 against the 0.18-0.48 the cfg's 0.42 was fitted on): 0.42 of it is 0.279 of the figure's
# height, 0.42 of 0.18-0.48 0.306, so the 3-D centre sat 2-3 px high, most on the tail's frames (issue 18).
# Chosen on training seeds 1-10 (scripts/evaluate_depth) for the largest smaller margin to the targets (median
# 5 cm, p95 12 cm) over centre_row 0.44-0.525 x surface_to_centre 0.14-0.17 in 0.005 steps (box 0.14-0.47;
# 3-D median / p95 cm): the cfg's 0.42 / 0.15 5.34 / 13.49; 0.47 / 0.15 4.44 / 12.24; 0.49 / 0.15 4.45 / 12.08;
# 0.49 / 0.16 4.71 / 11.55; 0.50 / 0.16 4.82 / 11.51. surface_to_centre 0.16: the tail's frames whose densest
# depth is an arm or a leg before the torso (too near) lose more than the median gains (+0.3 cm).
centre_row: 0.49
surface_to_centre: 0.16
