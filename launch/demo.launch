<launch>
  <!-- Plays a bag of silhouettes into the torso tracker; optionally shows the debug image in rviz. -->
  <arg name="bag" default="$(find torso_tracker)/rosbag/demo.bag" doc="bag with sensor_msgs/Image silhouettes"/>
  <arg name="image" default="/silhouette" doc="image topic in the bag"/>
  <arg name="rate" default="1.0" doc="playback rate"/>
  <arg name="loop" default="false" doc="loop the bag (the tracker resets when time jumps back)"/>
  <arg name="params" default="$(find torso_tracker)/config/default.yaml"/>
  <arg name="rviz" default="false" doc="open rviz on the debug image"/>
  <arg name="play" default="true" doc="false: start only the tracker (a script plays the bag itself)"/>

  <include file="$(find torso_tracker)/launch/torso_tracker.launch">
    <arg name="image" value="$(arg image)"/>
    <arg name="params" value="$(arg params)"/>
  </include>

  <arg name="loop_flag" value="--loop" if="$(arg loop)"/>
  <arg name="loop_flag" value="" unless="$(arg loop)"/>
  <!-- The wait gives the lazy nodelet time to subscribe before the first frame. -->
  <node if="$(arg play)" pkg="rosbag" type="play" name="player"
        args="--quiet --delay 2 --rate $(arg rate) $(arg loop_flag) $(arg bag) --topics $(arg image)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find torso_tracker)/rviz/torso_tracker.rviz"/>
</launch>
