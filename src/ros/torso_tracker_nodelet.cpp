// torso_tracker/torso_tracker: silhouette images in, TorsoStamped (primary figure), TorsoArray (every figure)
// and the debug image out.
#include <torso_tracker/TorsoTrackerConfig.h>
#include <torso_tracker/ros/exceptions.hpp>
#include <torso_tracker/ros/frame_processor.hpp>
#include <torso_tracker/ros/lazy_input.hpp>
#include <torso_tracker/ros/parameters.hpp>

#include <cv_bridge/cv_bridge.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <boost/thread/recursive_mutex.hpp>

#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <string>

namespace torso_tracker
{

class TorsoTrackerNodelet : public nodelet::Nodelet
{
public:
  ~TorsoTrackerNodelet() override
  {
    // Members go in reverse order: the input, the publishers and the reconfigure server (declared first) would
    // go after the mutexes and the state their callbacks use. Close them first; each shutdown waits for its
    // callback in progress and drops the queued ones (issue 19: a lock of a destroyed mutex at teardown).
    {
      std::lock_guard<std::mutex> lock(connect_mutex_);
      input_.close();
    }
    torso_pub_.shutdown();
    torsos_pub_.shutdown();
    debug_pub_.shutdown();
    reconfigure_server_.reset();
    NODELET_INFO("torso_tracker: frames in %lu, out %lu, dropped %lu", static_cast<unsigned long>(frames_in_),
                  static_cast<unsigned long>(frames_out_), static_cast<unsigned long>(frames_dropped_));
  }

private:
  using Config = TorsoTrackerConfig;
  using ReconfigureServer = dynamic_reconfigure::Server<Config>;

  void onInit() override;
  void connectCb();
  void imageCb(const sensor_msgs::ImageConstPtr& msg);
  void configCb(Config& config, uint32_t level);

  boost::shared_ptr<image_transport::ImageTransport> it_;
  LazyImageInput input_;
  image_transport::Publisher debug_pub_;
  ros::Publisher torso_pub_;
  ros::Publisher torsos_pub_;
  std::string input_topic_;
  ConfidenceModel confidence_model_ = defaultConfidenceModel();  // ~confidence_model, read once (issue 14)
  int queue_size_ = 1;
  bool lazy_ = true;

  // Guards input_ and the publishers while connectCb may already run (called from advertise()).
  std::mutex connect_mutex_;

  // Shared with the reconfigure server, which locks it around configCb and its own updates.
  boost::recursive_mutex config_mutex_;
  std::unique_ptr<ReconfigureServer> reconfigure_server_;
  Config config_;               // guarded by config_mutex_
  uint64_t config_generation_ = 0;  // guarded by config_mutex_; bumped on every accepted change

  // Only imageCb touches these; the lock keeps a new subscription's callback from overlapping an old one's.
  std::mutex process_mutex_;
  std::unique_ptr<FrameProcessor> processor_;
  uint64_t applied_generation_ = 0;

  std::atomic<uint64_t> frames_in_{0}, frames_out_{0}, frames_dropped_{0};
};

void TorsoTrackerNodelet::onInit()
{
  try
  {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("queue_size", queue_size_, 1);
    if (queue_size_ < 1)
    {
      NODELET_WARN("~queue_size %d < 1, using 1", queue_size_);
      queue_size_ = 1;
    }
    pnh.param("lazy", lazy_, true);
    if (!defaultConfidenceModelError().empty())
      NODELET_ERROR("%s; publishing the thesis's area confidence", defaultConfidenceModelError().c_str());
    std::string model_path;
    if (pnh.getParam("confidence_model", model_path) && !model_path.empty())
    {
      const std::string error = loadConfidenceModel(model_path, &confidence_model_);
      if (!error.empty())
        NODELET_ERROR("%s; using the built-in model", error.c_str());
    }
    input_topic_ = nh.resolveName("image");

    processor_ = std::make_unique<FrameProcessor>();
    // A launch file's or rosparam's bad value is rejected alone (named in the log) and the parameter server
    // set to what runs; the server below then starts from these values.
    Config start = Config::__getDefault__();
    for (const std::string& error : readParamServer(pnh, &start))
      NODELET_ERROR("torso_tracker: %s", error.c_str());
    // Reads the initial values from the private namespace and calls configCb once (level ~0).
    reconfigure_server_ = std::make_unique<ReconfigureServer>(config_mutex_, pnh);
    reconfigure_server_->setCallback([this](Config& config, uint32_t level) { configCb(config, level); });

    it_ = boost::make_shared<image_transport::ImageTransport>(nh);
    // Make sure connectCb() does not run between advertising and assigning the publishers.
    std::lock_guard<std::mutex> lock(connect_mutex_);
    input_.configure(it_, pnh, static_cast<uint32_t>(queue_size_), lazy_,
                     [this](const sensor_msgs::ImageConstPtr& msg) { imageCb(msg); });
    auto it_connect = [this](const image_transport::SingleSubscriberPublisher&) { connectCb(); };
    auto ros_connect = [this](const ros::SingleSubscriberPublisher&) { connectCb(); };
    // Queue 100 for the small TorsoStamped: a recorder that falls behind must not lose one (one output per frame).
    torso_pub_ = nh.advertise<TorsoStamped>("torso", 100, ros_connect, ros_connect);
    torsos_pub_ = nh.advertise<TorsoArray>("torsos", 100, ros_connect, ros_connect);
    debug_pub_ = it_->advertise("debug_image", 1, it_connect, it_connect);
    input_.update(false);  // opens the input now unless lazy
    NODELET_INFO("torso_tracker: input %s, outputs %s, %s and %s, %s", input_topic_.c_str(),
                 torso_pub_.getTopic().c_str(), torsos_pub_.getTopic().c_str(), debug_pub_.getTopic().c_str(),
                 lazy_ ? "lazy (subscribes when an output has a subscriber)" : "always subscribed");
  }
  catch (const std::exception& e)
  {
    NODELET_ERROR("torso_tracker: initialisation failed: %s", e.what());
  }
}

void TorsoTrackerNodelet::connectCb()
{
  try
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    const std::string change =
        input_.update(torso_pub_.getNumSubscribers() > 0 || torsos_pub_.getNumSubscribers() > 0 ||
                      debug_pub_.getNumSubscribers() > 0);
    if (!change.empty())
      NODELET_DEBUG("torso_tracker: %s", change.c_str());
  }
  catch (...)
  {
    NODELET_ERROR_THROTTLE(1.0, "torso_tracker: (un)subscribing %s failed: %s", input_topic_.c_str(),
                           describeCurrentException().c_str());
  }
}

void TorsoTrackerNodelet::configCb(Config& config, uint32_t level)
{
  // Called with config_mutex_ held by the server.
  try
  {
    // The server has clamped to the cfg ranges; not finite values and broken rules are set back here, and
    // the server then reports `config` as it is left: the state in effect.
    const Config current = config_generation_ > 0 ? config_ : Config::__getDefault__();
    for (const std::string& error : acceptChanges(current, &config))
      NODELET_ERROR("torso_tracker: %s", error.c_str());
    const std::string error = validateParams(toPipelineParams(config));
    if (!error.empty())
    {
      NODELET_ERROR("torso_tracker: rejected parameters (%s); keeping the previous ones", error.c_str());
      config = current;
      if (config_generation_ > 0)
        return;
    }
    config_ = config;
    ++config_generation_;
    NODELET_DEBUG("torso_tracker: parameters updated (level 0x%x)", level);
  }
  catch (...)
  {
    NODELET_ERROR("torso_tracker: reconfigure failed: %s", describeCurrentException().c_str());
  }
}

void TorsoTrackerNodelet::imageCb(const sensor_msgs::ImageConstPtr& msg)
{
  ++frames_in_;
  const std::string& topic = input_topic_;
  bool published = false;
  try
  {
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
      PipelineParams params = toPipelineParams(config);
      params.confidence_model = confidence_model_;
      const std::string error = processor_->setParams(params);
      if (!error.empty())
        NODELET_ERROR_THROTTLE(1.0, "torso_tracker: parameters not applied: %s", error.c_str());
      applied_generation_ = generation;
    }

    const bool want_debug = debug_pub_.getNumSubscribers() > 0;
    ProcessedFrame frame = processor_->process(*msg, want_debug);
    if (frame.time_reset)
      NODELET_WARN("torso_tracker: time went backwards on %s (a looping bag?): tracker reset", topic.c_str());
    if (!frame.ok)
    {
      ++frames_dropped_;
      NODELET_ERROR_THROTTLE(1.0, "torso_tracker: dropped an image from %s: %s", topic.c_str(), frame.error.c_str());
      return;
    }
    torso_pub_.publish(frame.torso);
    torsos_pub_.publish(frame.torsos);
    ++frames_out_;
    published = true;
    if (want_debug)
    {
      if (!frame.debug.empty())
        debug_pub_.publish(cv_bridge::CvImage(msg->header, "bgr8", frame.debug).toImageMsg());
      else
        NODELET_ERROR_THROTTLE(1.0, "torso_tracker: no debug image for %s: %s", topic.c_str(),
                               frame.debug_error.c_str());
    }
    NODELET_DEBUG_THROTTLE(10.0, "torso_tracker: frames in %lu, out %lu, dropped %lu",
                           static_cast<unsigned long>(frames_in_), static_cast<unsigned long>(frames_out_),
                           static_cast<unsigned long>(frames_dropped_));
    return;
  }
  catch (...)  // cv_bridge, OpenCV, CGAL, std: none may reach the manager
  {
    NODELET_ERROR_THROTTLE(1.0, "torso_tracker: image from %s: %s", topic.c_str(), describeCurrentException().c_str());
  }
  if (!published)
    ++frames_dropped_;
}

}  // namespace torso_tracker

PLUGINLIB_EXPORT_CLASS(torso_tracker::TorsoTrackerNodelet, nodelet::Nodelet)
