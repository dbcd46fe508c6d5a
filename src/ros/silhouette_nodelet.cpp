// torso_tracker/silhouette: camera images in, mono8 0/255 silhouettes (+ debug image) out.
#include <torso_tracker/SilhouetteConfig.h>
#include <torso_tracker/background_subtraction.hpp>
#include <torso_tracker/ros/image_input.hpp>
#include <torso_tracker/ros/image_nodelet.hpp>
#include <torso_tracker/ros/parameters.hpp>
#include <torso_tracker/stamp_order.hpp>

#include <cv_bridge/cv_bridge.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgproc.hpp>

#include <memory>
#include <string>
#include <vector>

namespace torso_tracker
{

class SilhouetteNodelet : public ImageNodelet<SilhouetteConfig>
{
public:
  SilhouetteNodelet() : ImageNodelet("silhouette", "background model") {}
  ~SilhouetteNodelet() override { shutdownImageNodelet(); }

private:
  void initProcessing(ros::NodeHandle&, ros::NodeHandle&) override { model_ = std::make_unique<BackgroundSubtraction>(); }
  std::vector<std::string> advertiseOutputs(ros::NodeHandle& nh, image_transport::ImageTransport& it) override;
  void shutdownOutputs() override
  {
    silhouette_pub_.shutdown();
    debug_pub_.shutdown();
  }
  bool outputsWanted() const override
  {
    return silhouette_pub_.getNumSubscribers() > 0 || debug_pub_.getNumSubscribers() > 0;
  }
  std::string validate(const Config& config) const override
  {
    return validateBackgroundParams(toBackgroundParams(config));
  }
  std::string apply(const Config& config) override { return model_->setParams(toBackgroundParams(config)); }
  void process(const sensor_msgs::ImageConstPtr& msg, ImageOutcome* outcome) override;

  image_transport::Publisher silhouette_pub_, debug_pub_;
  std::unique_ptr<BackgroundSubtraction> model_;
  StampOrder<ros::Time> stamps_;
};

std::vector<std::string> SilhouetteNodelet::advertiseOutputs(ros::NodeHandle&, image_transport::ImageTransport& it)
{
  // Queue 10: the tracker downstream must get every silhouette even when it lags a little.
  silhouette_pub_ = it.advertise("silhouette", 10, imageConnect(), imageConnect());
  debug_pub_ = it.advertise("debug_image", 1, imageConnect(), imageConnect());
  return {silhouette_pub_.getTopic(), debug_pub_.getTopic()};
}

void SilhouetteNodelet::process(const sensor_msgs::ImageConstPtr& msg, ImageOutcome* outcome)
{
  namespace enc = sensor_msgs::image_encodings;
  outcome->dropped = checkImage(*msg, {enc::BGR8, enc::RGB8, enc::MONO8});
  if (!outcome->dropped.empty())
    return;
  if (stamps_.wentBackwards(msg->header.stamp))
  {
    model_->reset();
    outcome->time_reset = true;
  }
  cv_bridge::CvImageConstPtr in = cv_bridge::toCvShare(msg);
  cv::Mat image = in->image;
  if (msg->encoding == enc::RGB8)
    cv::cvtColor(in->image, image, cv::COLOR_RGB2BGR);

  const bool want_debug = debug_pub_.getNumSubscribers() > 0;
  cv::Mat silhouette, raw;
  model_->apply(image, silhouette, want_debug ? &raw : nullptr);
  silhouette_pub_.publish(cv_bridge::CvImage(msg->header, enc::MONO8, silhouette).toImageMsg());
  outcome->published = true;
  if (want_debug)
    debug_pub_.publish(cv_bridge::CvImage(msg->header, enc::BGR8, drawSilhouetteDebug(image, raw, silhouette)).toImageMsg());
}

}  // namespace torso_tracker

PLUGINLIB_EXPORT_CLASS(torso_tracker::SilhouetteNodelet, nodelet::Nodelet)
