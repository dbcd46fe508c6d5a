// The torso in 3-D on the messages: camera_info -> intrinsics (image_geometry), the torso fields of
// TorsoStamped / TorsoArray from a depth image (the core's torsoPosition), rviz markers.
#pragma once

#include <torso_tracker/ros/msgs.hpp>
#include <torso_tracker/torso_position.hpp>

#include <opencv2/core.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

namespace torso_tracker
{

/// The rectified intrinsics of `info` (image_geometry::PinholeCameraModel); empty or why they are unusable.
std::string intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info, PinholeIntrinsics* k);

/// A depth image message (16UC1 / mono16 in mm, 32FC1 in m) as a cv::Mat sharing or copying its data;
/// empty or why it cannot be used.
std::string depthImage(const sensor_msgs::ImageConstPtr& msg, cv::Mat* depth);

/// Sets has_position, position and size of `torso` and of every entry of `torsos` that has a torso box,
/// from `depth` (same size as the silhouette the boxes are in) and the silhouette made from it.
void fillPositions(const cv::Mat& depth, const cv::Mat& silhouette, const PinholeIntrinsics& k, TorsoStamped* torso,
                   TorsoArray* torsos, const TorsoPositionParams& params = TorsoPositionParams());

/// A box (CUBE, torso size, depth = width) and an id text per torso with a position, in frame_id; a
/// DELETEALL first, so torsos that are gone disappear.
visualization_msgs::MarkerArray torsoMarkers(const TorsoArray& torsos, const std::string& frame_id);

}  // namespace torso_tracker
