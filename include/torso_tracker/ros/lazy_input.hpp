// The image input of a lazy nodelet (image_pipeline's connectCb pattern): subscribed only while one of the
// nodelet's outputs has a subscriber, or always when ~lazy is false. Shared by the nodelets of the package.
#pragma once

#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include <boost/function.hpp>
#include <boost/shared_ptr.hpp>

#include <string>

namespace torso_tracker
{

class LazyImageInput
{
public:
  using Callback = boost::function<void(const sensor_msgs::ImageConstPtr&)>;

  /// `image` is subscribed through `it` with the transport hints of `private_nh` (so ~image_transport works
  /// per nodelet). Call before advertising; `update` may run from advertise()'s connect callbacks.
  void configure(const boost::shared_ptr<image_transport::ImageTransport>& it, const ros::NodeHandle& private_nh,
                 uint32_t queue_size, bool lazy, const Callback& callback);

  /// Subscribes or unsubscribes so the input is open exactly when `wanted` (always when not lazy). The caller
  /// serialises calls (it holds its connect mutex). Returns what changed, for the log, or "" when nothing did.
  std::string update(bool wanted);

  /// Unsubscribes for good (the nodelet's destructor): update() does nothing after it. The subscriber's shutdown
  /// waits for an image callback in progress and drops the queued ones.
  void close();

  bool lazy() const { return lazy_; }
  bool subscribed() const { return static_cast<bool>(sub_); }

private:
  boost::shared_ptr<image_transport::ImageTransport> it_;
  ros::NodeHandle private_nh_;
  uint32_t queue_size_ = 1;
  bool lazy_ = true;
  Callback callback_;
  image_transport::Subscriber sub_;
};

}  // namespace torso_tracker
