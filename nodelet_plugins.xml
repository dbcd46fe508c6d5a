<library path="lib/libtorso_tracker_nodelet">
  <class name="torso_tracker/torso_tracker" type="torso_tracker::TorsoTrackerNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Tracks the human torso in silhouette images (image -> torso, debug_image).
    </description>
  </class>
</library>
