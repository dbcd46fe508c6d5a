<launch>
  <!-- Plays a depth bag (scripts/generate_depth_bag.py) into launch/depth_pipeline.launch; optionally rviz with
       rviz/torso_tracker.rviz (the torso markers in the depth camera's frame, the debug and depth images). -->
  <arg name="bag" default="" doc="bag with 16UC1 depth images and camera_info (scripts/generate_depth_bag.py); empty = none (a camera driver publishes)"/>
  <arg name="depth" default="/camera/depth/image_raw" doc="depth image topic in the bag"/>
  <arg name="camera_info" default="/camera/depth/camera_info" doc="its camera_info topic in the bag"/>
  <arg name="rate" default="1.0" doc="playback rate"/>
  <arg name="loop" default="false" doc="loop the bag (the tracker resets when time jumps back)"/>
  <arg name="rviz" default="false" doc="open rviz/torso_tracker.rviz"/>

  <include file="$(find torso_tracker)/launch/depth_pipeline.launch">
    <arg name="depth" value="$(arg depth)"/>
    <arg name="camera_info" value="$(arg camera_info)"/>
  </include>

  <arg name="loop_flag" value="--loop" if="$(arg loop)"/>
  <arg name="loop_flag" value="" unless="$(arg loop)"/>
  <!-- The wait gives the lazy nodelets time to subscribe before the first frame. -->
  <node if="$(eval arg('bag') != '')" pkg="rosbag" type="play" name="player"
        args="--quiet --delay 2 --rate $(arg rate) $(arg loop_flag) $(arg bag) --topics $(arg depth) $(arg camera_info)"/>

  <!-- rviz's "Input silhouette" panel shows the depth front end's silhouette. -->
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find torso_tracker)/rviz/torso_tracker.rviz">
    <remap from="/silhouette" to="/depth_silhouette"/>
  </node>
</launch>
