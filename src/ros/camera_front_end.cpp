#include <torso_tracker/ros/camera_front_end.hpp>

#include <torso_tracker/ros/parameters.hpp>

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgproc.hpp>

#include <exception>

namespace torso_tracker
{

std::string CameraFrontEnd::configure(const std::string& path)
{
  SilhouetteConfig config = SilhouetteConfig::__getDefault__();
  if (!path.empty())
  {
    const std::string error = loadSilhouetteConfigFile(path, &config);
    if (!error.empty())
      return error;
  }
  const std::string error = model_.setParams(toBackgroundParams(config));
  return error.empty() ? error : "invalid silhouette parameters: " + error;
}

std::string CameraFrontEnd::toImage(const sensor_msgs::Image& msg, cv::Mat* image)
{
  namespace enc = sensor_msgs::image_encodings;
  int code = -1;
  if (msg.encoding == enc::RGB8)
    code = cv::COLOR_RGB2BGR;
  else if (msg.encoding == enc::BGRA8)
    code = cv::COLOR_BGRA2BGR;
  else if (msg.encoding == enc::RGBA8)
    code = cv::COLOR_RGBA2BGR;
  else if (msg.encoding != enc::BGR8 && msg.encoding != enc::MONO8)
    return "unsupported camera encoding '" + msg.encoding + "' (bgr8, rgb8, bgra8, rgba8 and mono8 are accepted)";
  const int channels = enc::numChannels(msg.encoding);
  if (msg.width == 0 || msg.height == 0 || msg.step < msg.width * static_cast<uint32_t>(channels) ||
      msg.data.size() < static_cast<size_t>(msg.step) * msg.height)
    return "malformed image (" + std::to_string(msg.width) + "x" + std::to_string(msg.height) + ", step " +
           std::to_string(msg.step) + ", " + std::to_string(msg.data.size()) + " bytes)";
  cv::Mat view(static_cast<int>(msg.height), static_cast<int>(msg.width), CV_8UC(channels),
               const_cast<uint8_t*>(msg.data.data()), msg.step);
  if (code >= 0)
    cv::cvtColor(view, *image, code);
  else
    *image = view;
  return std::string();
}

std::string CameraFrontEnd::apply(const sensor_msgs::Image& msg, sensor_msgs::Image* silhouette, cv::Mat* raw,
                                  cv::Mat* colour)
{
  try
  {
    cv::Mat image, mask;
    const std::string error = toImage(msg, &image);
    if (!error.empty())
      return error;
    model_.apply(image, mask, raw);
    cv_bridge::CvImage(msg.header, sensor_msgs::image_encodings::MONO8, mask).toImageMsg(*silhouette);
    if (colour)
      *colour = image;  // bgr8 input: a view of msg's data, valid while msg is
    return std::string();
  }
  catch (const std::exception& e)
  {
    return std::string("background subtraction failed: ") + e.what();
  }
}

}  // namespace torso_tracker
