// torso_tracker/torso_position: the tracker's torso + torsos, the depth image and its camera_info in
// (message_filters, approximate time), the same messages with the torso in 3-D out, plus rviz markers.
// Thin: the 3-D fields come from fillPositions (src/ros/depth_positions.cpp -> core torsoPosition).
#include <torso_tracker/ros/depth_positions.hpp>
#include <torso_tracker/ros/exceptions.hpp>
#include <torso_tracker/ros/parameters.hpp>

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <boost/bind/bind.hpp>

#include <algorithm>
#include <memory>
#include <string>

namespace torso_tracker
{
using namespace boost::placeholders;

class TorsoPositionNodelet : public nodelet::Nodelet
{
private:
  using Policy = message_filters::sync_policies::ApproximateTime<TorsoStamped, TorsoArray, sensor_msgs::Image,
                                                                  sensor_msgs::CameraInfo>;

  void onInit() override
  {
    try
    {
      ros::NodeHandle& nh = getNodeHandle();
      int queue_size = 10;
      getPrivateNodeHandle().param("queue_size", queue_size, 10);
      queue_size = std::max(1, queue_size);
      TorsoPositionConfig config = TorsoPositionConfig::__getDefault__();
      for (const std::string& e : readParamServer(getPrivateNodeHandle(), &config))
        NODELET_ERROR("torso_position: parameter rejected: %s", e.c_str());
      params_ = toTorsoPositionParams(config);
      torso_sub_.subscribe(nh, "torso", static_cast<uint32_t>(queue_size));
      torsos_sub_.subscribe(nh, "torsos", static_cast<uint32_t>(queue_size));
      depth_sub_.subscribe(nh, "depth", static_cast<uint32_t>(queue_size));
      info_sub_.subscribe(nh, "camera_info", static_cast<uint32_t>(queue_size));
      sync_ = std::make_unique<message_filters::Synchronizer<Policy>>(Policy(static_cast<uint32_t>(queue_size)),
                                                                      torso_sub_, torsos_sub_, depth_sub_, info_sub_);
      sync_->registerCallback(boost::bind(&TorsoPositionNodelet::callback, this, _1, _2, _3, _4));
      torso_pub_ = nh.advertise<TorsoStamped>("torso_3d", 10);
      torsos_pub_ = nh.advertise<TorsoArray>("torsos_3d", 10);
      markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("torso_markers", 10);
      depth_topic_ = nh.resolveName("depth");
      NODELET_INFO("torso_position: torso, torsos, %s and %s in (approximate time); torso_3d, torsos_3d, "
                   "torso_markers out", depth_topic_.c_str(), nh.resolveName("camera_info").c_str());
    }
    catch (...)
    {
      NODELET_ERROR("torso_position: initialisation failed: %s", describeCurrentException().c_str());
    }
  }

  void callback(const TorsoStamped::ConstPtr& torso, const TorsoArray::ConstPtr& torsos,
                const sensor_msgs::ImageConstPtr& depth_msg, const sensor_msgs::CameraInfoConstPtr& info)
  {
    try
    {
      PinholeIntrinsics k;
      cv::Mat depth;
      std::string error = intrinsicsFromCameraInfo(*info, &k);
      if (error.empty())
        error = depthImage(depth_msg, &depth);
      if (error.empty() && (depth.cols != static_cast<int>(info->width) || depth.rows != static_cast<int>(info->height)))
        error = "depth image size differs from camera_info's";
      if (!error.empty())
      {
        NODELET_ERROR_THROTTLE(1.0, "torso_position: dropped a frame of %s: %s", depth_topic_.c_str(), error.c_str());
        return;
      }
      TorsoStamped out_torso = *torso;
      TorsoArray out_torsos = *torsos;
      fillPositions(depth, cv::Mat(), k, &out_torso, &out_torsos, params_);
      torso_pub_.publish(out_torso);
      torsos_pub_.publish(out_torsos);
      markers_pub_.publish(torsoMarkers(out_torsos, depth_msg->header.frame_id));
    }
    catch (...)
    {
      NODELET_ERROR_THROTTLE(1.0, "torso_position: frame of %s: %s", depth_topic_.c_str(),
                             describeCurrentException().c_str());
    }
  }

  message_filters::Subscriber<TorsoStamped> torso_sub_;
  message_filters::Subscriber<TorsoArray> torsos_sub_;
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  ros::Publisher torso_pub_, torsos_pub_, markers_pub_;
  std::string depth_topic_;
  TorsoPositionParams params_;
};

}  // namespace torso_tracker

PLUGINLIB_EXPORT_CLASS(torso_tracker::TorsoPositionNodelet, nodelet::Nodelet)
