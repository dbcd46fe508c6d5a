<launch>
  <!-- Depth front end + tracker + torso in 3-D in one manager: depth image -> depth_silhouette -> torso_tracker
       -> torso, torsos; torso_position (with depth and camera_info, approximate time) -> torso_3d, torsos_3d,
       torso_markers. -->
  <arg name="depth" default="/camera/depth/image_raw" doc="input topic: depth images (16UC1 mm or 32FC1 m)"/>
  <arg name="camera_info" default="/camera/depth/camera_info"
       doc="the depth image's camera_info (for the torso in 3-D)"/>
  <arg name="manager" default="" doc="globally qualified name of a running nodelet manager; empty = start one"/>
  <arg name="silhouette" default="/depth_silhouette" doc="topic between the two nodelets (mono8 silhouettes)"/>
  <arg name="tracker_params" default="$(find torso_tracker)/config/depth.yaml"
       doc="YAML file with the torso tracker's parameters (depth.yaml: the box of depth-made figures)"/>
  <arg name="position_params" default="$(find torso_tracker)/config/depth_position.yaml"
       doc="YAML file with the torso_position nodelet's parameters (keys of cfg/TorsoPosition.cfg)"/>
  <arg name="respawn" default="false" doc="restart the nodelets (and the own manager) when they die"/>

  <arg name="own_manager" value="$(eval arg('manager') == '')"/>
  <arg name="manager_name" value="/depth_pipeline_manager" if="$(arg own_manager)"/>
  <arg name="manager_name" value="$(arg manager)" unless="$(arg own_manager)"/>
  <arg if="$(arg respawn)" name="bond" value=""/>
  <arg unless="$(arg respawn)" name="bond" value="--no-bond"/>

  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="depth_pipeline_manager" args="manager"
        output="screen" respawn="$(arg respawn)"/>

  <!-- Parameters: cfg/DepthSilhouette.cfg (defaults there; set them here or with dynamic_reconfigure). -->
  <node pkg="nodelet" type="nodelet" name="depth_silhouette"
        args="load torso_tracker/depth_silhouette $(arg manager_name) $(arg bond)" output="screen"
        respawn="$(arg respawn)">
    <remap from="image" to="$(arg depth)"/>
    <remap from="silhouette" to="$(arg silhouette)"/>
  </node>

  <include file="$(find torso_tracker)/launch/torso_tracker.launch">
    <arg name="image" value="$(arg silhouette)"/>
    <arg name="manager" value="$(arg manager_name)"/>
    <arg name="params" value="$(arg tracker_params)"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>

  <node pkg="nodelet" type="nodelet" name="torso_position"
        args="load torso_tracker/torso_position $(arg manager_name) $(arg bond)" output="screen"
        respawn="$(arg respawn)">
    <remap from="torso" to="/torso"/>
    <remap from="torsos" to="/torsos"/>
    <remap from="depth" to="$(arg depth)"/>
    <remap from="camera_info" to="$(arg camera_info)"/>
    <remap from="torso_3d" to="/torso_3d"/>
    <remap from="torsos_3d" to="/torsos_3d"/>
    <remap from="torso_markers" to="/torso_markers"/>
    <rosparam command="load" file="$(arg position_params)"/>
  </node>
</launch>
