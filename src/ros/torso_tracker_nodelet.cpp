// torso_tracker/torso_tracker: silhouette images in, TorsoStamped (primary figure), TorsoArray (every figure)
// and the debug image out.
#include <torso_tracker/TorsoTrackerConfig.h>
#include <torso_tracker/ros/frame_processor.hpp>
#include <torso_tracker/ros/image_nodelet.hpp>
#include <torso_tracker/ros/parameters.hpp>

#include <cv_bridge/cv_bridge.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>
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
    torso_pub_.shutdown();
    torsos_pub_.shutdown();
    debug_pub_.shutdown();
  }
  std::string validate(const Config& config) const override;
  std::string apply(const Config& config) override;
  void process(const sensor_msgs::ImageConstPtr& msg, ImageOutcome* outcome) override;

  image_transport::Publisher debug_pub_;
  ros::Publisher torso_pub_;
  ros::Publisher torsos_pub_;
  ConfidenceModel confidence_model_ = defaultConfidenceModel();  // ~confidence_model, read once (issue 14)
  std::unique_ptr<FrameProcessor> processor_;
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
  ProcessedFrame frame = processor_->process(*msg, want_debug);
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
