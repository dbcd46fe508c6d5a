// torso_tracker/torso_tracker: silhouette images in, TorsoStamped (primary figure), TorsoArray (every figure)
// and the debug image out.
#include <torso_tracker/TorsoTrackerConfig.h>
#include <torso_tracker/ros/frame_processor.hpp>
#include <torso_tracker/ros/image_input.hpp>
#include <torso_tracker/ros/image_nodelet.hpp>
#include <torso_tracker/ros/parameters.hpp>

#include <cv_bridge/cv_bridge.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace torso_tracker
{

class TorsoTrackerNodelet : public ImageNodelet<TorsoTrackerConfig>
{
public:
  TorsoTrackerNodelet() : ImageNodelet("torso_tracker", "tracker") {}
  ~TorsoTrackerNodelet() override { shutdownImageNodelet(); }

private:
  void initProcessing(ros::NodeHandle& nh, ros::NodeHandle& pnh) override;
  std::vector<std::string> advertiseOutputs(ros::NodeHandle& nh, image_transport::ImageTransport& it) override;
  bool outputsWanted() const override;
  void shutdownOutputs() override
  {
    colour_sub_.shutdown();
    torso_pub_.shutdown();
    torsos_pub_.shutdown();
    debug_pub_.shutdown();
  }
  void followInput(bool open, image_transport::ImageTransport& it) override;
  void colourCb(const sensor_msgs::ImageConstPtr& msg);
  cv_bridge::CvImageConstPtr colourOf(const sensor_msgs::Image& silhouette);
  std::string validate(const Config& config) const override;
  std::string apply(const Config& config) override;
  void process(const sensor_msgs::ImageConstPtr& msg, ImageOutcome* outcome) override;

  image_transport::Publisher debug_pub_;
  ros::Publisher torso_pub_;
  ros::Publisher torsos_pub_;
  ConfidenceModel confidence_model_ = defaultConfidenceModel();  // ~confidence_model, read once (issue 14)
  std::unique_ptr<FrameProcessor> processor_;
  // ~use_colour: the camera images the silhouettes were made from (colour_image), matched by stamp, give each
  // figure its colours (issue 15: people who cross keep their ids). Read once.
  bool use_colour_ = false;
  image_transport::Subscriber colour_sub_;
  std::mutex colour_mutex_;
  std::deque<sensor_msgs::ImageConstPtr> colours_;  // the newest keep_colours_; guarded by colour_mutex_
  size_t keep_colours_ = 8;
};

void TorsoTrackerNodelet::initProcessing(ros::NodeHandle&, ros::NodeHandle& pnh)
{
  if (!defaultConfidenceModelError().empty())
    NODELET_ERROR("%s; publishing the thesis's area confidence", defaultConfidenceModelError().c_str());
  std::string model_path;
  if (pnh.getParam("confidence_model", model_path) && !model_path.empty())
  {
    const std::string error = loadConfidenceModel(model_path, &confidence_model_);
    if (!error.empty())
      NODELET_ERROR("%s; using the built-in model", error.c_str());
  }
  processor_ = std::make_unique<FrameProcessor>();
  pnh.param("use_colour", use_colour_, false);
  // A silhouette comes after its camera image by the front end's time and queue: as many as our own queue and
  // a few more (camera_pipeline.launch gives both nodelets one queue_size).
  int queue_size = 1;
  pnh.param("queue_size", queue_size, 1);
  keep_colours_ = static_cast<size_t>(std::clamp(queue_size, 1, 1000)) + 8;
}

void TorsoTrackerNodelet::followInput(bool open, image_transport::ImageTransport& it)
{
  if (!use_colour_ || open == static_cast<bool>(colour_sub_))
    return;
  if (!open)
  {
    colour_sub_.shutdown();
    std::lock_guard<std::mutex> lock(colour_mutex_);
    colours_.clear();
    return;
  }
  const image_transport::TransportHints hints("raw", ros::TransportHints(), getPrivateNodeHandle());
  colour_sub_ = it.subscribe("colour_image", static_cast<uint32_t>(keep_colours_), &TorsoTrackerNodelet::colourCb,
                             this, hints);
  NODELET_INFO("torso_tracker: figure colours from %s", colour_sub_.getTopic().c_str());
}

void TorsoTrackerNodelet::colourCb(const sensor_msgs::ImageConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(colour_mutex_);
  colours_.push_back(msg);
  while (colours_.size() > keep_colours_)
    colours_.pop_front();
}

// The camera image with the silhouette's stamp as BGR, or null (none kept, another size, not convertible): the
// frame is then tracked without colours.
cv_bridge::CvImageConstPtr TorsoTrackerNodelet::colourOf(const sensor_msgs::Image& silhouette)
{
  if (!use_colour_)
    return nullptr;
  sensor_msgs::ImageConstPtr match;
  {
    std::lock_guard<std::mutex> lock(colour_mutex_);
    for (const auto& c : colours_)
      if (c->header.stamp == silhouette.header.stamp)
        match = c;
  }
  const std::string topic = colour_sub_.getTopic();
  if (!match)
  {
    NODELET_WARN_THROTTLE(5.0, "torso_tracker: no image on %s with the stamp of the silhouette from %s: tracked "
                          "without colours", topic.c_str(), inputTopic().c_str());
    return nullptr;
  }
  if (match->width != silhouette.width || match->height != silhouette.height)
  {
    NODELET_WARN_THROTTLE(5.0, "torso_tracker: %s is %ux%u, the silhouette %ux%u: tracked without colours",
                          topic.c_str(), match->width, match->height, silhouette.width, silhouette.height);
    return nullptr;
  }
  namespace enc = sensor_msgs::image_encodings;
  const std::string bad = checkImage(*match, {enc::BGR8, enc::RGB8, enc::MONO8});  // what the front end takes
  if (!bad.empty())
  {
    NODELET_ERROR_THROTTLE(1.0, "torso_tracker: image from %s not used for colours: %s", topic.c_str(), bad.c_str());
    return nullptr;
  }
  try
  {
    return cv_bridge::toCvShare(match, enc::BGR8);
  }
  catch (const cv_bridge::Exception& e)
  {
    NODELET_ERROR_THROTTLE(1.0, "torso_tracker: image from %s (%s) has no colours: %s", topic.c_str(),
                           match->encoding.c_str(), e.what());
    return nullptr;
  }
}

std::vector<std::string> TorsoTrackerNodelet::advertiseOutputs(ros::NodeHandle& nh, image_transport::ImageTransport& it)
{
  // Queue 100 for the small TorsoStamped: a recorder that falls behind must not lose one (one output per frame).
  torso_pub_ = nh.advertise<TorsoStamped>("torso", 100, rosConnect(), rosConnect());
  torsos_pub_ = nh.advertise<TorsoArray>("torsos", 100, rosConnect(), rosConnect());
  debug_pub_ = it.advertise("debug_image", 1, imageConnect(), imageConnect());
  return {torso_pub_.getTopic(), torsos_pub_.getTopic(), debug_pub_.getTopic()};
}

bool TorsoTrackerNodelet::outputsWanted() const
{
  return torso_pub_.getNumSubscribers() > 0 || torsos_pub_.getNumSubscribers() > 0 ||
         debug_pub_.getNumSubscribers() > 0;
}

std::string TorsoTrackerNodelet::validate(const Config& config) const
{
  return validateParams(toPipelineParams(config));
}

std::string TorsoTrackerNodelet::apply(const Config& config)
{
  PipelineParams params = toPipelineParams(config);
  params.confidence_model = confidence_model_;
  return processor_->setParams(params);
}

void TorsoTrackerNodelet::process(const sensor_msgs::ImageConstPtr& msg, ImageOutcome* outcome)
{
  const bool want_debug = debug_pub_.getNumSubscribers() > 0;
  const cv_bridge::CvImageConstPtr colour = colourOf(*msg);
  ProcessedFrame frame = processor_->process(*msg, want_debug, colour ? colour->image : cv::Mat());
  outcome->time_reset = frame.time_reset;
  if (!frame.ok)
  {
    outcome->dropped = frame.error;
    return;
  }
  torso_pub_.publish(frame.torso);
  torsos_pub_.publish(frame.torsos);
  outcome->published = true;
  if (!want_debug)
    return;
  if (!frame.debug.empty())
    debug_pub_.publish(cv_bridge::CvImage(msg->header, "bgr8", frame.debug).toImageMsg());
  else
    NODELET_ERROR_THROTTLE(1.0, "torso_tracker: no debug image for %s: %s", inputTopic().c_str(),
                           frame.debug_error.c_str());
}

}  // namespace torso_tracker

PLUGINLIB_EXPORT_CLASS(torso_tracker::TorsoTrackerNodelet, nodelet::Nodelet)
