<library path="lib/libtorso_tracker_nodelet">
  <class name="torso_tracker/torso_tracker" type="torso_tracker::TorsoTrackerNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Tracks the human torso in silhouette images (image -> torso, debug_image).
    </description>
  </class>
  <class name="torso_tracker/silhouette" type="torso_tracker::SilhouetteNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Camera front end: background subtraction (MOG2 or KNN), shadow removal and morphology turn camera
      images into silhouettes (image -> silhouette, debug_image).
    </description>
  </class>
  <class name="torso_tracker/depth_silhouette" type="torso_tracker::DepthSilhouetteNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Depth front end: a learnt background depth, a depth-growing margin, range limits and speckle
      removal turn depth images (16UC1 mm or 32FC1 m) into silhouettes (image -> silhouette).
    </description>
  </class>
  <class name="torso_tracker/torso_position" type="torso_tracker::TorsoPositionNodelet" base_class_type="nodelet::Nodelet">
    <description>
      The torso in 3-D: torso, torsos, depth and camera_info in (approximate time), torso_3d, torsos_3d
      (position, size, has_position) and torso_markers (visualization_msgs/MarkerArray) out.
    </description>
  </class>
</library>
