<launch>
  <!-- The torso tracker nodelet, in its own manager or loaded into an existing one. -->
  <arg name="image" default="/silhouette" doc="input topic: silhouette images (sensor_msgs/Image)"/>
  <arg name="manager" default="" doc="globally qualified name of a running nodelet manager; empty = start one"/>
  <arg name="params" default="$(find torso_tracker)/config/default.yaml" doc="YAML file with the parameters"/>
  <arg name="node_name" default="torso_tracker" doc="name of the nodelet (its private namespace holds the params)"/>
  <arg name="respawn" default="false" doc="restart the nodelet (and its own manager) when it dies"/>
  <arg name="queue_size" default="" doc="input queue; empty = the value in params (1: always the newest frame)"/>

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
    <param if="$(eval arg('queue_size') != '')" name="queue_size" value="$(arg queue_size)" type="int"/>
  </node>
</launch>
