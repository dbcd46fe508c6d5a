// torso_tracker/depth_silhouette: depth images (16UC1 mm, 32FC1 m) in, mono8 0/255 silhouettes out.
// Thin: checks the image, applies the parameters, runs the core's DepthSilhouette, publishes.
#include <torso_tracker/ros/exceptions.hpp>
#include <torso_tracker/ros/lazy_input.hpp>
#include <torso_tracker/ros/parameters.hpp>
#include <torso_tracker/DepthSilhouetteConfig.h>
#include <torso_tracker/depth_silhouette.hpp>

#include <cv_bridge/cv_bridge.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/image_encodings.h>

#include <boost/thread/recursive_mutex.hpp>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

namespace torso_tracker
{
namespace
{
// Empty if `msg` is a well-formed 16UC1/mono16 or 32FC1 depth image within the limits; otherwise why not.
std::string checkDepthImage(const sensor_msgs::Image& msg)
{
  namespace enc = sensor_msgs::image_encodings;
  uint64_t bytes = 0;
  if (msg.encoding == enc::TYPE_16UC1 || msg.encoding == enc::MONO16)
    bytes = 2;
  else if (msg.encoding == enc::TYPE_32FC1)
    bytes = 4;
  else
    return "unsupported encoding '" + msg.encoding + "' (16UC1 in mm and 32FC1 in m are accepted)";
  if (msg.width == 0 || msg.height == 0)
    return "zero size";
  if (msg.width > 8192 || msg.height > 8192 || static_cast<uint64_t>(msg.width) * msg.height > 25000000ull)
    return "image of " + std::to_string(msg.width) + "x" + std::to_string(msg.height) + " is over the limits";
  if (static_cast<uint64_t>(msg.step) < msg.width * bytes)
    return "step " + std::to_string(msg.step) + " is less than width * " + std::to_string(bytes);
  if (msg.data.size() < static_cast<uint64_t>(msg.step) * msg.height)
    return "data has " + std::to_string(msg.data.size()) + " bytes, step * height is " +
           std::to_string(static_cast<uint64_t>(msg.step) * msg.height);
  return std::string();
}
}  // namespace

class DepthSilhouetteNodelet : public nodelet::Nodelet
{
public:
  ~DepthSilhouetteNodelet() override
  {
    NODELET_INFO("depth_silhouette: frames in %lu, out %lu, dropped %lu", static_cast<unsigned long>(frames_in_),
                 static_cast<unsigned long>(frames_out_), static_cast<unsigned long>(frames_dropped_));
  }

private:
  using Config = DepthSilhouetteConfig;
  using ReconfigureServer = dynamic_reconfigure::Server<Config>;

  void onInit() override;
  void connectCb();
  void imageCb(const sensor_msgs::ImageConstPtr& msg);
  void configCb(Config& config, uint32_t level);
  void applyConfig();

  boost::shared_ptr<image_transport::ImageTransport> it_;
  LazyImageInput input_;
  image_transport::Publisher silhouette_pub_;
  std::string input_topic_;
  std::mutex connect_mutex_;  // guards input_ and the publisher against connectCb during advertise()

  boost::recursive_mutex config_mutex_;  // shared with the reconfigure server
  std::unique_ptr<ReconfigureServer> reconfigure_server_;
  Config config_;                   // guarded by config_mutex_
  uint64_t config_generation_ = 0;  // guarded by config_mutex_

  std::mutex process_mutex_;  // only imageCb: the background sees one frame at a time, in order
  DepthSilhouette model_;
  uint64_t applied_generation_ = 0;
  ros::Time last_stamp_;
  cv::Mat silhouette_;

  std::atomic<uint64_t> frames_in_{0}, frames_out_{0}, frames_dropped_{0};
};

void DepthSilhouetteNodelet::onInit()
{
  try
  {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    int queue_size = 1;
    bool lazy = true;
    pnh.param("queue_size", queue_size, 1);
    pnh.param("lazy", lazy, true);
    if (queue_size < 1)
    {
      NODELET_WARN("depth_silhouette: ~queue_size %d < 1, using 1", queue_size);
      queue_size = 1;
    }
    input_topic_ = nh.resolveName("image");
    Config start = Config::__getDefault__();
    for (const std::string& error : readParamServer(pnh, &start))
      NODELET_ERROR("depth_silhouette: %s", error.c_str());
    reconfigure_server_ = std::make_unique<ReconfigureServer>(config_mutex_, pnh);
    reconfigure_server_->setCallback([this](Config& config, uint32_t level) { configCb(config, level); });

    it_ = boost::make_shared<image_transport::ImageTransport>(nh);
    std::lock_guard<std::mutex> lock(connect_mutex_);
    input_.configure(it_, pnh, static_cast<uint32_t>(queue_size), lazy,
                     [this](const sensor_msgs::ImageConstPtr& msg) { imageCb(msg); });
    auto connect = [this](const image_transport::SingleSubscriberPublisher&) { connectCb(); };
    silhouette_pub_ = it_->advertise("silhouette", 10, connect, connect);
    input_.update(false);  // opens the input now unless lazy
    NODELET_INFO("depth_silhouette: input %s, output %s, %s", input_topic_.c_str(),
                 silhouette_pub_.getTopic().c_str(), lazy ? "lazy" : "always subscribed");
  }
  catch (...)
  {
    NODELET_ERROR("depth_silhouette: initialisation failed: %s", describeCurrentException().c_str());
  }
}

void DepthSilhouetteNodelet::connectCb()
{
  try
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    const std::string change = input_.update(silhouette_pub_.getNumSubscribers() > 0);
    if (!change.empty())
      NODELET_DEBUG("depth_silhouette: %s", change.c_str());
  }
  catch (...)
  {
    NODELET_ERROR_THROTTLE(1.0, "depth_silhouette: (un)subscribing %s failed: %s", input_topic_.c_str(),
                           describeCurrentException().c_str());
  }
}

void DepthSilhouetteNodelet::configCb(Config& config, uint32_t /*level*/)
{
  // Called with config_mutex_ held by the server; `config` is left as what is in effect.
  try
  {
    const Config current = config_generation_ > 0 ? config_ : Config::__getDefault__();
    for (const std::string& error : acceptChanges(current, &config))
      NODELET_ERROR("depth_silhouette: %s", error.c_str());
    const std::string error = validateDepthSilhouetteParams(toDepthSilhouetteParams(config));
    if (!error.empty())
    {
      NODELET_ERROR("depth_silhouette: rejected parameters (%s); keeping the previous ones", error.c_str());
      config = current;
      if (config_generation_ > 0)
        return;
    }
    config_ = config;
    ++config_generation_;
  }
  catch (...)
  {
    NODELET_ERROR("depth_silhouette: reconfigure failed: %s", describeCurrentException().c_str());
  }
}

// With process_mutex_ held: the latest reconfigured parameters into the model.
void DepthSilhouetteNodelet::applyConfig()
{
  Config config;
  {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    if (config_generation_ == applied_generation_)
      return;
    config = config_;
    applied_generation_ = config_generation_;
  }
  const std::string error = model_.setParams(toDepthSilhouetteParams(config));
  if (!error.empty())
    NODELET_ERROR_THROTTLE(1.0, "depth_silhouette: parameters not applied: %s", error.c_str());
}

void DepthSilhouetteNodelet::imageCb(const sensor_msgs::ImageConstPtr& msg)
{
  ++frames_in_;
  try
  {
    const std::string bad = checkDepthImage(*msg);
    if (!bad.empty())
    {
      ++frames_dropped_;
      NODELET_ERROR_THROTTLE(1.0, "depth_silhouette: dropped an image from %s: %s", input_topic_.c_str(),
                             bad.c_str());
      return;
    }
    std::lock_guard<std::mutex> process_lock(process_mutex_);
    applyConfig();
    if (!last_stamp_.isZero() && msg->header.stamp < last_stamp_)
    {
      NODELET_WARN("depth_silhouette: time went backwards on %s (a looping bag?): background learnt again",
                   input_topic_.c_str());
      model_.reset();
    }
    last_stamp_ = msg->header.stamp;
    // toCvShare: no copy; byte order as the message says (a big-endian 16UC1 is swapped by cv_bridge).
    cv_bridge::CvImageConstPtr in = msg->is_bigendian ? cv_bridge::toCvCopy(msg) : cv_bridge::toCvShare(msg);
    model_.apply(in->image, silhouette_);
    silhouette_pub_.publish(
        cv_bridge::CvImage(msg->header, sensor_msgs::image_encodings::MONO8, silhouette_).toImageMsg());
    ++frames_out_;
    return;
  }
  catch (...)  // cv_bridge, OpenCV, std: none may reach the manager
  {
    NODELET_ERROR_THROTTLE(1.0, "depth_silhouette: image from %s: %s", input_topic_.c_str(),
                           describeCurrentException().c_str());
  }
  ++frames_dropped_;
}

}  // namespace torso_tracker

PLUGINLIB_EXPORT_CLASS(torso_tracker::DepthSilhouetteNodelet, nodelet::Nodelet)
