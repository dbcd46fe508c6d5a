# Tracker parameters of the camera path (launch/camera_pipeline.launch, track_bag --camera): the keys of
# config/default.yaml that differ there; every other key keeps its cfg/TorsoTracker.cfg default.
publish_unconfirmed: true  # a person's first frames are published (vtest A-F mean IoU 0.609 -> 0.630)
# The box: real people's torsos run to the jacket bottom. By-eye labels of vtest A-F (tuned on; G/H held
# back) measure the camera path best at 0.17-0.53 of the figure height (mean IoU 0.630 -> 0.666); the
# generator's anatomy (the silhouette default, 0.18-0.48 since session 8) stays the package default (docs/camera_front_end.md).
torso_top: 0.14      # 0.17 until issue 15's seventh round: the ROI's floor / ceil put the top up to a pixel high
torso_bottom: 0.53
# The preprocessing's blur (sigma 1.5) and threshold: at the silhouette default 80 the first pixel outside a straight
# edge (93 of 255 there) becomes figure, every figure a pixel larger on each side (the box 2 px too wide). 100 is the
# lowest threshold that keeps an edge where the front end put it (issue 15, seventh round; docs/camera_front_end.md).
threshold: 100
# A box edge that jumps for a frame or two (a head seen forward of the trunk is outside the column the top is read
# in): put back at the track's median over 5 frames when it moved more than 0.08 figure heights
# (docs/camera_front_end.md: vtest 0-299 mean IoU 0.692 -> 0.700, IoU >= 0.5 94 -> 96 %).
box_median_frames: 5
