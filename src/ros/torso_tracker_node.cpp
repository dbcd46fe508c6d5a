// Standalone torso_tracker: hosts the nodelet in this process (same code, no manager needed).
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <exception>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "torso_tracker");
  try
  {
    if (ros::names::remap("image") == "image")
      ROS_WARN("torso_tracker: the topic 'image' has not been remapped. Typical command line:\n"
               "\trosrun torso_tracker torso_tracker_node image:=<silhouette topic>");

    nodelet::Loader loader;
    const nodelet::M_string remappings(ros::names::getRemappings());
    const nodelet::V_string nodelet_args;
    if (!loader.load(ros::this_node::getName(), "torso_tracker/torso_tracker", remappings, nodelet_args))
    {
      ROS_FATAL("torso_tracker: could not load the nodelet torso_tracker/torso_tracker (is devel/setup.bash "
                "sourced?)");
      return 1;
    }
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("torso_tracker: %s", e.what());
    return 1;
  }
  return 0;
}
