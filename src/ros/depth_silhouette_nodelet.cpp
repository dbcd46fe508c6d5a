// torso_tracker/depth_silhouette: depth images (16UC1 mm, 32FC1 m) in, mono8 0/255 silhouettes out.
// Thin: the skeleton (image_nodelet.hpp) checks the image and applies the parameters; this runs the core's
// DepthSilhouette and publishes.
#include <torso_tracker/ros/image_input.hpp>
#include <torso_tracker/ros/image_nodelet.hpp>
#include <torso_tracker/ros/parameters.hpp>
#include <torso_tracker/DepthSilhouetteConfig.h>
#include <torso_tracker/depth_silhouette.hpp>
#include <torso_tracker/stamp_order.hpp>

#include <cv_bridge/cv_bridge.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/image_encodings.h>

#include <string>
#include <vector>

namespace torso_tracker
{

class DepthSilhouetteNodelet : public ImageNodelet<DepthSilhouetteConfig>
{
public:
  DepthSilhouetteNodelet() : ImageNodelet("depth_silhouette", "background (learnt again)") {}
  ~DepthSilhouetteNodelet() override { shutdownImageNodelet(); }

private:
  void initProcessing(ros::NodeHandle&, ros::NodeHandle&) override {}
  std::vector<std::string> advertiseOutputs(ros::NodeHandle&, image_transport::ImageTransport& it) override
  {
    silhouette_pub_ = it.advertise("silhouette", 10, imageConnect(), imageConnect());
    return {silhouette_pub_.getTopic()};
  }
  void shutdownOutputs() override { silhouette_pub_.shutdown(); }
  bool outputsWanted() const override { return silhouette_pub_.getNumSubscribers() > 0; }
  std::string validate(const Config& config) const override
  {
    return validateDepthSilhouetteParams(toDepthSilhouetteParams(config));
  }
  std::string apply(const Config& config) override { return model_.setParams(toDepthSilhouetteParams(config)); }
  void process(const sensor_msgs::ImageConstPtr& msg, ImageOutcome* outcome) override;

  image_transport::Publisher silhouette_pub_;
  DepthSilhouette model_;
  StampOrder<ros::Time> stamps_;
  cv::Mat silhouette_;
};

void DepthSilhouetteNodelet::process(const sensor_msgs::ImageConstPtr& msg, ImageOutcome* outcome)
{
  namespace enc = sensor_msgs::image_encodings;
  outcome->dropped = checkImage(*msg, {enc::TYPE_16UC1, enc::MONO16, enc::TYPE_32FC1});
  if (!outcome->dropped.empty())
    return;
  if (stamps_.wentBackwards(msg->header.stamp))
  {
    model_.reset();
    outcome->time_reset = true;
  }
  // toCvShare: no copy; byte order as the message says (a big-endian 16UC1 is swapped by cv_bridge).
  cv_bridge::CvImageConstPtr in = msg->is_bigendian ? cv_bridge::toCvCopy(msg) : cv_bridge::toCvShare(msg);
  model_.apply(in->image, silhouette_);
  silhouette_pub_.publish(cv_bridge::CvImage(msg->header, enc::MONO8, silhouette_).toImageMsg());
  outcome->published = true;
}

}  // namespace torso_tracker

PLUGINLIB_EXPORT_CLASS(torso_tracker::DepthSilhouetteNodelet, nodelet::Nodelet)
