// The torso in 3-D on the messages (no algorithm here: the core's torsoPosition does the work).
#include <torso_tracker/ros/depth_positions.hpp>

#include <cv_bridge/cv_bridge.h>
#include <image_geometry/pinhole_camera_model.h>
#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace torso_tracker
{
namespace
{
template <typename Msg>
void fillOne(const cv::Mat& depth, const cv::Mat& silhouette, const PinholeIntrinsics& k,
             const TorsoPositionParams& params, Msg* msg)
{
  msg->has_position = false;
  const cv::Rect box(static_cast<int>(msg->box.x_offset), static_cast<int>(msg->box.y_offset),
                     static_cast<int>(msg->box.width), static_cast<int>(msg->box.height));
  if (box.area() <= 0)
    return;
  std::vector<cv::Point2f> polygon;
  if (msg->torso_segment >= 0 && msg->torso_segment < static_cast<int>(msg->segments.size()))
    for (const auto& p : msg->segments[static_cast<size_t>(msg->torso_segment)].polygon.points)
      polygon.emplace_back(p.x, p.y);
  const TorsoPosition pos = torsoPosition(depth, silhouette, polygon, box, k, params);
  if (!pos.valid)
    return;
  msg->has_position = true;
  msg->position.x = pos.centre.x;
  msg->position.y = pos.centre.y;
  msg->position.z = pos.centre.z;
  msg->size.x = pos.width;
  msg->size.y = pos.height;
  msg->size.z = 0.0;
}
}  // namespace

std::string intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info, PinholeIntrinsics* k)
{
  image_geometry::PinholeCameraModel model;
  try
  {
    model.fromCameraInfo(info);
  }
  catch (const std::exception& e)
  {
    return std::string("camera_info not usable: ") + e.what();
  }
  if (!(model.fx() > 0.0) || !(model.fy() > 0.0) || !std::isfinite(model.cx()) || !std::isfinite(model.cy()))
    return "camera_info has no focal length (P or K is zero)";
  *k = PinholeIntrinsics{model.fx(), model.fy(), model.cx(), model.cy()};
  return std::string();
}

std::string depthImage(const sensor_msgs::ImageConstPtr& msg, cv::Mat* depth)
{
  namespace enc = sensor_msgs::image_encodings;
  if (msg->encoding != enc::TYPE_16UC1 && msg->encoding != enc::MONO16 && msg->encoding != enc::TYPE_32FC1)
    return "depth encoding '" + msg->encoding + "' (16UC1 in mm and 32FC1 in m are accepted)";
  try
  {
    *depth = msg->is_bigendian ? cv_bridge::toCvCopy(msg)->image : cv_bridge::toCvShare(msg)->image;
  }
  catch (const std::exception& e)
  {
    return std::string("depth image not readable: ") + e.what();
  }
  return std::string();
}

void fillPositions(const cv::Mat& depth, const cv::Mat& silhouette, const PinholeIntrinsics& k, TorsoStamped* torso,
                   TorsoArray* torsos, const TorsoPositionParams& params)
{
  if (torso)
    fillOne(depth, silhouette, k, params, torso);
  if (torsos)
    for (TrackedTorso& t : torsos->torsos)
      fillOne(depth, silhouette, k, params, &t);
}

visualization_msgs::MarkerArray torsoMarkers(const TorsoArray& torsos, const std::string& frame_id)
{
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header = torsos.header;
  clear.header.frame_id = frame_id;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  for (const TrackedTorso& t : torsos.torsos)
  {
    if (!t.has_position)
      continue;
    visualization_msgs::Marker box;
    box.header = clear.header;
    box.ns = "torso";
    box.id = t.track_id;
    box.type = visualization_msgs::Marker::CUBE;
    box.action = visualization_msgs::Marker::ADD;
    box.pose.position = t.position;
    box.pose.orientation.w = 1.0;
    box.scale.x = std::max(0.05, t.size.x);
    box.scale.y = std::max(0.05, t.size.y);
    box.scale.z = std::max(0.05, 0.6 * t.size.x);  // a torso is about 0.6 times as deep as wide
    box.color.r = t.state == "tracked" ? 0.1f : 0.9f;
    box.color.g = t.state == "tracked" ? 0.8f : 0.6f;
    box.color.b = 0.2f;
    box.color.a = 0.6f;
    box.lifetime = ros::Duration(0.5);
    out.markers.push_back(box);
    visualization_msgs::Marker text = box;
    text.ns = "torso_id";
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.text = std::to_string(t.track_id);
    text.pose.position.y -= 0.5 * box.scale.y + 0.15;  // above the box (optical y points down)
    text.scale.x = text.scale.y = 0.0;
    text.scale.z = 0.2;
    text.color.r = text.color.g = text.color.b = text.color.a = 1.0f;
    out.markers.push_back(text);
  }
  return out;
}

}  // namespace torso_tracker
