# Tracker parameters of the depth path (launch/depth_pipeline.launch, track_bag --depth-topic): the keys of
# config/default.yaml that differ there; every other key keeps its cfg/TorsoTracker.cfg default.
# The box: a depth camera gets no return from hair and loses pixels at the silhouette's edges, so a depth-made
# figure's top is about 4 px (3 % of its height) below the head's. Measured with scripts/evaluate_depth on the
# depth generator's training seeds 1-10 (top, bottom: box IoU depth / perfect silhouettes, 3-D median / p95 cm):
# 0.18-0.48 (the silhouette default) 0.700 / 0.756, 4.4 / 12.2; 0.17-0.48 0.722, 4.5 / 12.6; 0.16-0.48 0.741,
# 4.8 / 12.8; 0.16-0.47 0.751, 5.0 / 13.2; 0.15-0.47 0.761, 5.3 / 13.6. A higher box costs the 3-D centre a little
# (the torso segment carved along it reaches the neck); 0.16 kept the median within 5 cm.
# Session 9, after the box's pixels became those whose centres it holds (pixelBox) and the default torso_top 0.175
# (training seeds 1-10, the same columns): 0.16-0.48 0.718 / 0.762, 4.4 / 12.5; 0.15-0.48 0.737, 4.6 / 12.8;
# 0.15-0.49 0.725, 4.5 / 12.4; 0.14-0.48 0.747, 5.1 / 13.2. 0.15 keeps the median within 5 cm.
# Session 10 (issue 18; config/depth_position.yaml now places the 3-D centre's row in this box, so the box is
# chosen for its IoU): the depth-made figure lacks ~3.5 % of its top (hair, edge holes), so the default's
# fractions rescaled to the shorter figure are (0.175 - 0.035) / 0.965 = 0.145 and (0.48 - 0.035) / 0.965 =
# 0.461. Training seeds 1-10, box IoU depth (perfect 0.762): 0.15-0.48 0.737; 0.15-0.47 0.745; 0.15-0.46 0.745;
# 0.16-0.47 0.726; 0.14-0.48 0.747; 0.14-0.47 0.756; 0.14-0.46 0.756; 0.13-0.48 0.742; 0.13-0.47 0.751.
# 0.14-0.47 (0.14-0.46 costs the 3-D centre more: 4.8 / 13.0 cm against 4.5 / 12.5 at centre_row 0.46).
torso_top: 0.14
torso_bottom: 0.47
# Session 11 (issue 18): held out (seeds 1000-1013) the committed settings missed the 95th percentile (12.8 cm,
# target 12), so the bend and the lean were tuned further on the training seeds 1-10 only (3-D median / p95 cm,
# box IoU depth; perfect 0.762): the defaults 0.04 / 25 4.71 / 11.55, 0.756. A depth-made figure loses its feet'
# pixels at the floor (edge holes), so its lowest point jitters more than a bend_tolerance of 0.04 allows:
# bend_tolerance 0.06 4.69 / 11.65; 0.08 4.73 / 11.14, 0.759; 0.12 4.67 / 11.17; lean_min_angle 15 4.67 / 11.41;
# 20 4.67 / 11.31; 35 4.73 / 11.89. Together: 0.08 with 17.5 4.68 / 11.14, with 20 4.69 / 10.91, 0.760, with
# 22.5 4.71 / 11.04; 0.10 with 20 4.67 / 11.25; 0.12 with 20 4.65 / 10.91. 0.08 / 20 lowered the tail on both
# halves (seeds 1-5 10.71 -> 9.22, 6-10 12.78 -> 11.56; dance 22.8 -> 18.7, squat 12.4 -> 11.2).
bend_tolerance: 0.08
lean_min_angle: 20.0
