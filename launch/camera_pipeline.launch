<launch>
  <!-- Camera front end + tracker in one manager: camera image -> silhouette -> torso_tracker -> torso. -->
  <arg name="image" default="/camera/image_raw" doc="input topic: camera images (bgr8, rgb8 or mono8)"/>
  <arg name="manager" default="" doc="globally qualified name of a running nodelet manager; empty = start one"/>
  <arg name="silhouette" default="/silhouette" doc="topic between the two nodelets (mono8 silhouettes)"/>
  <arg name="silhouette_params" default="$(find torso_tracker)/config/silhouette.yaml"
       doc="YAML file with the silhouette nodelet's parameters (cfg/Silhouette.cfg)"/>
  <arg name="tracker_params" default="$(find torso_tracker)/config/default.yaml"
       doc="YAML file with the torso tracker's parameters"/>
  <arg name="camera_params" default="$(find torso_tracker)/config/camera.yaml"
       doc="tracker parameters of the camera path, loaded over tracker_params (empty = none)"/>
  <arg name="confidence_model" default="$(find torso_tracker)/config/camera_confidence_model.yaml"
       doc="the camera path's calibrated confidence (scripts/fit_camera_confidence); empty = the silhouette path's"/>
  <arg name="queue_size" default="" doc="input queue of both nodelets; empty = the values in the params files"/>
  <arg name="respawn" default="false" doc="restart the nodelets (and the own manager) when they die"/>
  <arg name="use_colour" default="true" doc="the tracker also reads the camera images for the figures' colours"/>

  <arg name="own_manager" value="$(eval arg('manager') == '')"/>
  <arg name="manager_name" value="/camera_pipeline_manager" if="$(arg own_manager)"/>
  <arg name="manager_name" value="$(arg manager)" unless="$(arg own_manager)"/>
  <arg if="$(arg respawn)" name="bond" value=""/>
  <arg unless="$(arg respawn)" name="bond" value="--no-bond"/>

  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="camera_pipeline_manager" args="manager"
        output="screen" respawn="$(arg respawn)"/>

  <node pkg="nodelet" type="nodelet" name="silhouette"
        args="load torso_tracker/silhouette $(arg manager_name) $(arg bond)" output="screen" respawn="$(arg respawn)">
    <remap from="image" to="$(arg image)"/>
    <remap from="silhouette" to="$(arg silhouette)"/>
    <remap from="debug_image" to="silhouette_debug_image"/>
    <rosparam command="load" file="$(arg silhouette_params)"/>
    <param if="$(eval arg('queue_size') != '')" name="queue_size" value="$(arg queue_size)" type="int"/>
  </node>

  <include file="$(find torso_tracker)/launch/torso_tracker.launch">
    <arg name="image" value="$(arg silhouette)"/>
    <arg name="manager" value="$(arg manager_name)"/>
    <arg name="params" value="$(arg tracker_params)"/>
    <arg name="overlay_params" value="$(arg camera_params)"/>
    <arg name="confidence_model" value="$(arg confidence_model)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="queue_size" value="$(arg queue_size)"/>
    <arg name="colour_image" value="$(arg image)" if="$(arg use_colour)"/>
  </include>
</launch>
