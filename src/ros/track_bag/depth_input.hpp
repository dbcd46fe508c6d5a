// track_bag --depth-topic (issue 18): the depth front end and the bag's camera_info messages (matched by nearest
// stamp).
#pragma once

#include <torso_tracker/depth_silhouette.hpp>
#include <torso_tracker/torso_position.hpp>

#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace torso_tracker
{
namespace track_bag
{

struct DepthInput
{
  torso_tracker::DepthSilhouette model;
  std::vector<sensor_msgs::CameraInfoConstPtr> infos;  ///< in stamp order
  cv::Mat silhouette;
  torso_tracker::TorsoPositionParams position;  ///< --position-params, else config/depth_position.yaml
  uint64_t without_info = 0;

  /// Reads every CameraInfo on `topic` (each through BagMessageReader, bag_guard.hpp); empty or the error (a
  /// message that cannot be read: "cannot read message N (counting from 0) on '<topic>' ...").
  std::string load(const std::string& path, const std::string& topic);

  /// The camera_info nearest to `stamp` within 50 ms (approximate time), or null.
  const sensor_msgs::CameraInfo* nearest(const ros::Time& stamp) const;

  /// The depth image of `image` into *depth and its silhouette into *silhouette (mono8, the image's header);
  /// empty or why the frame is dropped.
  std::string apply(const sensor_msgs::ImageConstPtr& image, cv::Mat* depth, sensor_msgs::Image* silhouette_msg);
};

}  // namespace track_bag
}  // namespace torso_tracker
