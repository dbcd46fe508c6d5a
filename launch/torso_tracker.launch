<launch>
  <!-- The torso tracker nodelet, in its own manager or loaded into an existing one. -->
  <arg name="image" default="/silhouette" doc="input topic: silhouette images (sensor_msgs/Image)"/>
  <arg name="manager" default="" doc="globally qualified name of a running nodelet manager; empty = start one"/>
  <arg name="params" default="$(find torso_tracker)/config/default.yaml" doc="YAML file with the parameters"/>
  <arg name="node_name" default="torso_tracker" doc="name of the nodelet (its private namespace holds the params)"/>
  <arg name="respawn" default="false" doc="restart the nodelet (and its own manager) when it dies"/>
  <arg name="queue_size" default="" doc="input queue; empty = the value in params (1: always the newest frame)"/>
  <arg name="overlay_params" default="" doc="a second YAML file loaded after params (its keys win); empty = none"/>
  <arg name="confidence_model" default="" doc="calibrated-confidence model (~confidence_model); empty = the built-in one"/>
  <arg name="colour_image" default=""
       doc="camera images the silhouettes were made from (same stamps), for the figures' colours; empty = none"/>

  <arg name="own_manager" value="$(eval arg('manager') == '')"/>
  <arg name="manager_name" value="$(arg node_name)_manager" if="$(arg own_manager)"/>
  <arg name="manager_name" value="$(arg manager)" unless="$(arg own_manager)"/>
  <arg if="$(arg respawn)" name="bond" value=""/>
  <arg unless="$(arg respawn)" name="bond" value="--no-bond"/>

  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="$(arg manager_name)" args="manager"
        output="screen" respawn="$(arg respawn)"/>

  <node pkg="nodelet" type="nodelet" name="$(arg node_name)"
        args="load torso_tracker/torso_tracker $(arg manager_name) $(arg bond)" output="screen"
        respawn="$(arg respawn)">
    <remap from="image" to="$(arg image)"/>
    <rosparam command="load" file="$(arg params)"/>
    <rosparam if="$(eval arg('overlay_params') != '')" command="load" file="$(arg overlay_params)"/>
    <param if="$(eval arg('confidence_model') != '')" name="confidence_model" value="$(arg confidence_model)"/>
    <param if="$(eval arg('queue_size') != '')" name="queue_size" value="$(arg queue_size)" type="int"/>
    <param if="$(eval arg('colour_image') != '')" name="use_colour" value="true"/>
    <remap if="$(eval arg('colour_image') != '')" from="colour_image" to="$(arg colour_image)"/>
  </node>
</launch>
