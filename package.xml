<?xml version="1.0"?>
<package format="2">
  <name>torso_tracker</name>
  <version>0.1.0</version>
  <description>
    Finds and tracks the human torso in a stream of silhouette images: contour extraction,
    Delaunay-based flow-discretization segmentation, back-window area confidence and
    partial-Hausdorff matching. A ROS-free core library, a nodelet, a standalone node and offline tools.
  </description>
  <maintainer email="dev@torso-tracker.invalid">torso_tracker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>rosbag</depend>
  <depend>roslib</depend>
  <depend>image_geometry</depend>
  <depend>visualization_msgs</depend>
  <depend>message_filters</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <build_depend>libopencv-dev</build_depend>
  <build_depend>libcgal-dev</build_depend>
  <depend>yaml-cpp</depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
