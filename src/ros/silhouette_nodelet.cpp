// torso_tracker/silhouette: camera images in, mono8 0/255 silhouettes (+ debug image) out.
#include <torso_tracker/ros/exceptions.hpp>
#include <torso_tracker/ros/lazy_input.hpp>
#include <torso_tracker/ros/parameters.hpp>
#include <torso_tracker/SilhouetteConfig.h>
#include <torso_tracker/background_subtraction.hpp>

#include <cv_bridge/cv_bridge.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgproc.hpp>

#include <boost/thread/recursive_mutex.hpp>

#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <string>

namespace torso_tracker
{
namespace
{
// Empty if `msg` is a well-formed bgr8/rgb8/mono8 image within the limits; otherwise why not.
std::string checkImage(const sensor_msgs::Image& msg)
{
  namespace enc = sensor_msgs::image_encodings;
  int channels = 0;
  if (msg.encoding == enc::BGR8 || msg.encoding == enc::RGB8)
    channels = 3;
  else if (msg.encoding == enc::MONO8)
    channels = 1;
  else
    return "unsupported encoding '" + msg.encoding + "' (bgr8, rgb8 and mono8 are accepted)";
  if (msg.width == 0 || msg.height == 0)
    return "zero size";
  if (msg.width > 8192 || msg.height > 8192 || static_cast<uint64_t>(msg.width) * msg.height > 25000000ull)
    return "image of " + std::to_string(msg.width) + "x" + std::to_string(msg.height) + " is over the limits";
  if (static_cast<uint64_t>(msg.step) < static_cast<uint64_t>(msg.width) * channels)
    return "step " + std::to_string(msg.step) + " is less than width * channels";
  if (msg.data.size() < static_cast<uint64_t>(msg.step) * msg.height)
    return "data has " + std::to_string(msg.data.size()) + " bytes, step * height is " +
           std::to_string(static_cast<uint64_t>(msg.step) * msg.height);
  return std::string();
}
}  // namespace

class SilhouetteNodelet : public nodelet::Nodelet
{
public:
  ~SilhouetteNodelet() override
  {
    // Members go in reverse order: the input, the publishers and the reconfigure server (declared first) would
    // go after the mutexes and the state their callbacks use. Close them first; each shutdown waits for its
    // callback in progress and drops the queued ones (issue 19: a lock of a destroyed mutex at teardown).
    {
      std::lock_guard<std::mutex> lock(connect_mutex_);
      input_.close();
    }
    silhouette_pub_.shutdown();
    debug_pub_.shutdown();
    reconfigure_server_.reset();
    NODELET_INFO("silhouette: frames in %lu, out %lu, dropped %lu", static_cast<unsigned long>(frames_in_),
                 static_cast<unsigned long>(frames_out_), static_cast<unsigned long>(frames_dropped_));
  }

private:
  using Config = SilhouetteConfig;
  using ReconfigureServer = dynamic_reconfigure::Server<Config>;

  void onInit() override;
  void connectCb();
  void imageCb(const sensor_msgs::ImageConstPtr& msg);
  void configCb(Config& config, uint32_t level);

  boost::shared_ptr<image_transport::ImageTransport> it_;
  LazyImageInput input_;
  image_transport::Publisher silhouette_pub_, debug_pub_;
  std::string input_topic_;
  int queue_size_ = 1;
  bool lazy_ = true;

  std::mutex connect_mutex_;  // guards input_ and the publishers against connectCb during advertise()

  boost::recursive_mutex config_mutex_;  // shared with the reconfigure server
  std::unique_ptr<ReconfigureServer> reconfigure_server_;
  Config config_;                    // guarded by config_mutex_
  uint64_t config_generation_ = 0;   // guarded by config_mutex_

  std::mutex process_mutex_;  // only imageCb: the model sees one frame at a time, in order
  std::unique_ptr<BackgroundSubtraction> model_;
  uint64_t applied_generation_ = 0;
  ros::Time last_stamp_;

  std::atomic<uint64_t> frames_in_{0}, frames_out_{0}, frames_dropped_{0};
};

void SilhouetteNodelet::onInit()
{
  try
  {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("queue_size", queue_size_, 1);
    if (queue_size_ < 1)
    {
      NODELET_WARN("silhouette: ~queue_size %d < 1, using 1", queue_size_);
      queue_size_ = 1;
    }
    pnh.param("lazy", lazy_, true);
    input_topic_ = nh.resolveName("image");

    model_ = std::make_unique<BackgroundSubtraction>();
    // A launch file's or rosparam's bad value is rejected alone (named in the log) and the parameter server
    // set to what runs; the server below then starts from these values.
    Config start = Config::__getDefault__();
    for (const std::string& error : readParamServer(pnh, &start))
      NODELET_ERROR("silhouette: %s", error.c_str());
    reconfigure_server_ = std::make_unique<ReconfigureServer>(config_mutex_, pnh);
    reconfigure_server_->setCallback([this](Config& config, uint32_t level) { configCb(config, level); });

    it_ = boost::make_shared<image_transport::ImageTransport>(nh);
    std::lock_guard<std::mutex> lock(connect_mutex_);
    input_.configure(it_, getPrivateNodeHandle(), static_cast<uint32_t>(queue_size_), lazy_,
                     [this](const sensor_msgs::ImageConstPtr& msg) { imageCb(msg); });
    auto connect = [this](const image_transport::SingleSubscriberPublisher&) { connectCb(); };
    // Queue 10: the tracker downstream must get every silhouette even when it lags a little.
    silhouette_pub_ = it_->advertise("silhouette", 10, connect, connect);
    debug_pub_ = it_->advertise("debug_image", 1, connect, connect);
    input_.update(false);  // opens the input now unless lazy
    NODELET_INFO("silhouette: input %s, outputs %s and %s, %s", input_topic_.c_str(),
                 silhouette_pub_.getTopic().c_str(), debug_pub_.getTopic().c_str(),
                 lazy_ ? "lazy (subscribes when an output has a subscriber)" : "always subscribed");
  }
  catch (const std::exception& e)
  {
    NODELET_ERROR("silhouette: initialisation failed: %s", e.what());
  }
}

void SilhouetteNodelet::connectCb()
{
  try
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    const std::string change =
        input_.update(silhouette_pub_.getNumSubscribers() > 0 || debug_pub_.getNumSubscribers() > 0);
    if (!change.empty())
      NODELET_DEBUG("silhouette: %s", change.c_str());
  }
  catch (...)
  {
    NODELET_ERROR_THROTTLE(1.0, "silhouette: (un)subscribing %s failed: %s", input_topic_.c_str(),
                           describeCurrentException().c_str());
  }
}

void SilhouetteNodelet::configCb(Config& config, uint32_t level)
{
  // Called with config_mutex_ held by the server.
  try
  {
    // The server has clamped to the cfg ranges; not finite values and broken rules are set back here, and
    // the server then reports `config` as it is left: the state in effect.
    const Config current = config_generation_ > 0 ? config_ : Config::__getDefault__();
    for (const std::string& error : acceptChanges(current, &config))
      NODELET_ERROR("silhouette: %s", error.c_str());
    const std::string error = validateBackgroundParams(toBackgroundParams(config));
    if (!error.empty())
    {
      NODELET_ERROR("silhouette: rejected parameters (%s); keeping the previous ones", error.c_str());
      config = current;
      if (config_generation_ > 0)
        return;
    }
    config_ = config;
    ++config_generation_;
    NODELET_DEBUG("silhouette: parameters updated (level 0x%x)", level);
  }
  catch (...)
  {
    NODELET_ERROR("silhouette: reconfigure failed: %s", describeCurrentException().c_str());
  }
}

void SilhouetteNodelet::imageCb(const sensor_msgs::ImageConstPtr& msg)
{
  ++frames_in_;
  const std::string& topic = input_topic_;
  bool published = false;
  try
  {
    const std::string bad = checkImage(*msg);
    if (!bad.empty())
    {
      ++frames_dropped_;
      NODELET_ERROR_THROTTLE(1.0, "silhouette: dropped an image from %s: %s", topic.c_str(), bad.c_str());
      return;
    }
    std::lock_guard<std::mutex> process_lock(process_mutex_);
    Config config;
    uint64_t generation = 0;
    {
      boost::recursive_mutex::scoped_lock lock(config_mutex_);
      generation = config_generation_;
      if (generation != applied_generation_)
        config = config_;
    }
    if (generation != applied_generation_)
    {
      const std::string error = model_->setParams(toBackgroundParams(config));
      if (!error.empty())
        NODELET_ERROR_THROTTLE(1.0, "silhouette: parameters not applied: %s", error.c_str());
      applied_generation_ = generation;
    }
    if (!last_stamp_.isZero() && msg->header.stamp < last_stamp_)
    {
      NODELET_WARN("silhouette: time went backwards on %s (a looping bag?): background model reset", topic.c_str());
      model_->reset();
    }
    last_stamp_ = msg->header.stamp;

    cv_bridge::CvImageConstPtr in = cv_bridge::toCvShare(msg);
    cv::Mat image = in->image;
    if (msg->encoding == sensor_msgs::image_encodings::RGB8)
      cv::cvtColor(in->image, image, cv::COLOR_RGB2BGR);

    const bool want_debug = debug_pub_.getNumSubscribers() > 0;
    cv::Mat silhouette, raw;
    model_->apply(image, silhouette, want_debug ? &raw : nullptr);
    silhouette_pub_.publish(cv_bridge::CvImage(msg->header, sensor_msgs::image_encodings::MONO8, silhouette).toImageMsg());
    ++frames_out_;
    published = true;
    if (want_debug)
      debug_pub_.publish(cv_bridge::CvImage(msg->header, sensor_msgs::image_encodings::BGR8,
                                            drawSilhouetteDebug(image, raw, silhouette)).toImageMsg());
    return;
  }
  catch (...)  // cv_bridge, OpenCV, CGAL, std: none may reach the manager
  {
    NODELET_ERROR_THROTTLE(1.0, "silhouette: image from %s: %s", topic.c_str(), describeCurrentException().c_str());
  }
  if (!published)
    ++frames_dropped_;
}

}  // namespace torso_tracker

PLUGINLIB_EXPORT_CLASS(torso_tracker::SilhouetteNodelet, nodelet::Nodelet)
