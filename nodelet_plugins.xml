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
</library>
