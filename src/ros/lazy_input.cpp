#include <torso_tracker/ros/lazy_input.hpp>

namespace torso_tracker
{

void LazyImageInput::configure(const boost::shared_ptr<image_transport::ImageTransport>& it,
                               const ros::NodeHandle& private_nh, uint32_t queue_size, bool lazy,
                               const Callback& callback)
{
  it_ = it;
  private_nh_ = private_nh;
  queue_size_ = queue_size;
  lazy_ = lazy;
  callback_ = callback;
}

std::string LazyImageInput::update(bool wanted)
{
  if (!it_)
    return "";
  const bool open = wanted || !lazy_;
  if (open && !sub_)
  {
    image_transport::TransportHints hints("raw", ros::TransportHints(), private_nh_);
    sub_ = it_->subscribe("image", queue_size_, callback_, ros::VoidPtr(), hints);
    return "subscribed to " + sub_.getTopic() + " (transport " + sub_.getTransport() + ")";
  }
  if (!open && sub_)
  {
    const std::string topic = sub_.getTopic();
    sub_.shutdown();
    return "no subscribers left: unsubscribed from " + topic;
  }
  return "";
}

void LazyImageInput::close()
{
  it_.reset();
  sub_.shutdown();
}

}  // namespace torso_tracker
