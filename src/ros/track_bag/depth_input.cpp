#include "depth_input.hpp"

#include "bag_guard.hpp"

#include <torso_tracker/ros/depth_positions.hpp>

#include <cv_bridge/cv_bridge.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cmath>
#include <exception>

namespace torso_tracker
{
namespace track_bag
{

std::string DepthInput::load(const std::string& path, const std::string& topic)
{
  rosbag::Bag bag;
  const std::string error = openInputBag(path, &bag);
  if (!error.empty())
    return error;
  BagMessageReader reader(path, topic);
  try
  {
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    uint64_t index = 0;
    for (const rosbag::MessageInstance& m : view)
    {
      if (m.isType<sensor_msgs::CameraInfo>())  // other types on the topic are passed over
        infos.push_back(reader.read<sensor_msgs::CameraInfo>(m, index));
      ++index;
    }
  }
  catch (const std::exception& e)
  {
    infos.clear();
    return e.what();  // "cannot read message N (counting from 0) on '<topic>' ...", or rosbag's
  }
  if (infos.empty())
    return "no sensor_msgs/CameraInfo on '" + topic + "' in '" + path + "' (--camera-info-topic)";
  std::stable_sort(infos.begin(), infos.end(),
                   [](const auto& a, const auto& b) { return a->header.stamp < b->header.stamp; });
  return std::string();
}

const sensor_msgs::CameraInfo* DepthInput::nearest(const ros::Time& stamp) const
{
  auto it = std::lower_bound(infos.begin(), infos.end(), stamp,
                             [](const auto& info, const ros::Time& t) { return info->header.stamp < t; });
  const sensor_msgs::CameraInfo* best = nullptr;
  double best_dt = 0.05;
  for (auto c : {it, it == infos.begin() ? infos.end() : it - 1})
    if (c != infos.end())
    {
      const double dt = std::fabs(((*c)->header.stamp - stamp).toSec());
      if (dt <= best_dt)
      {
        best_dt = dt;
        best = c->get();
      }
    }
  return best;
}

std::string DepthInput::apply(const sensor_msgs::ImageConstPtr& image, cv::Mat* depth,
                              sensor_msgs::Image* silhouette_msg)
{
  std::string error = torso_tracker::depthImage(image, depth);
  if (error.empty())
  {
    try
    {
      model.apply(*depth, silhouette);
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  }
  if (error.empty())
    cv_bridge::CvImage(image->header, sensor_msgs::image_encodings::MONO8, silhouette).toImageMsg(*silhouette_msg);
  return error;
}

}  // namespace track_bag
}  // namespace torso_tracker
