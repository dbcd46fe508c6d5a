# Tracker parameters of the camera path (launch/camera_pipeline.launch, track_bag --camera): the keys of
# config/default.yaml that differ there; every other key keeps its cfg/TorsoTracker.cfg default.
publish_unconfirmed: true  # a person's first frames are published (vtest A-F mean IoU 0.609 -> 0.630)
# The box: real people's torsos run to the jacket bottom. By-eye labels of vtest A-F (tuned on; G/H held
# back) measure the camera path best at 0.17-0.53 of the figure height (mean IoU 0.630 -> 0.666); the
# generator's anatomy (the silhouette default, 0.18-0.48 since session 8) stays the package default (docs/camera_front_end.md).
torso_top: 0.17
torso_bottom: 0.53
# A box edge that jumps for a frame or two (a head seen forward of the trunk is outside the column the top is read
# in): put back at the track's median over 5 frames when it moved more than 0.08 figure heights
# (docs/camera_front_end.md: vtest 0-299 mean IoU 0.692 -> 0.700, IoU >= 0.5 94 -> 96 %).
box_median_frames: 5
