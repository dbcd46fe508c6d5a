#include <torso_tracker/ros/image_input.hpp>

#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <sstream>

namespace torso_tracker
{
namespace
{
namespace enc = sensor_msgs::image_encodings;

struct EncodingInfo
{
  int cv_type = -1;  // -1: unsupported
  bool binarize = false;
};

EncodingInfo encodingInfo(const std::string& encoding)
{
  if (encoding == enc::MONO8 || encoding == enc::TYPE_8UC1)
    return {CV_8UC1, false};
  if (encoding == enc::BGR8 || encoding == enc::RGB8)
    return {CV_8UC3, true};
  if (encoding == enc::BGRA8 || encoding == enc::RGBA8)
    return {CV_8UC4, true};
  if (encoding == enc::MONO16 || encoding == enc::TYPE_16UC1)
    return {CV_16UC1, true};
  return {};
}

const std::vector<std::string>& maskEncodings()
{
  static const std::vector<std::string> encodings = {enc::MONO8, enc::TYPE_8UC1, enc::BGR8,   enc::RGB8,
                                                     enc::BGRA8, enc::RGBA8,    enc::MONO16, enc::TYPE_16UC1};
  return encodings;
}

// "a, b or c"
std::string listOf(const std::vector<std::string>& names)
{
  std::string out;
  for (size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

}  // namespace

std::string checkImage(const sensor_msgs::Image& msg, const std::vector<std::string>& encodings,
                       const ImageLimits& limits)
{
  if (std::find(encodings.begin(), encodings.end(), msg.encoding) == encodings.end())
    return "unsupported encoding '" + msg.encoding + "' (expected " + listOf(encodings) + ")";
  std::ostringstream why;
  if (msg.width == 0 || msg.height == 0)
  {
    why << "empty image (" << msg.width << "x" << msg.height << ")";
    return why.str();
  }
  // 64-bit arithmetic: width, height and step are uint32 and their products overflow 32 bits.
  const uint64_t width = msg.width, height = msg.height, step = msg.step;
  if (width > static_cast<uint64_t>(limits.max_side) || height > static_cast<uint64_t>(limits.max_side) ||
      width * height > static_cast<uint64_t>(limits.max_pixels))
  {
    why << "image " << width << "x" << height << " is over the size limit (" << limits.max_side << " px a side, "
        << limits.max_pixels << " px)";
    return why.str();
  }
  uint64_t channel_bytes = 0, row_bytes = 0;
  try
  {
    channel_bytes = static_cast<uint64_t>(enc::bitDepth(msg.encoding)) / 8;
    row_bytes = width * channel_bytes * static_cast<uint64_t>(enc::numChannels(msg.encoding));
  }
  catch (const std::exception& e)  // an encoding of `encodings` that image_encodings does not know
  {
    return "encoding '" + msg.encoding + "' has no known pixel size: " + e.what();
  }
  if (step < row_bytes)
  {
    why << "step " << step << " is smaller than width * bytes per pixel = " << row_bytes << " for " << msg.encoding;
    return why.str();
  }
  if (channel_bytes > 1 && step % channel_bytes != 0)
  {
    why << "step " << step << " is not a multiple of the " << channel_bytes << "-byte channel size of "
        << msg.encoding;
    return why.str();
  }
  // The last row needs only row_bytes, but a well-formed message has step * height bytes.
  if (static_cast<uint64_t>(msg.data.size()) != step * height)
  {
    why << "data size " << msg.data.size() << " does not match step * height = " << step * height;
    return why.str();
  }
  return std::string();
}

bool isSupportedEncoding(const std::string& encoding)
{
  const std::vector<std::string>& all = maskEncodings();
  return std::find(all.begin(), all.end(), encoding) != all.end();
}

std::string imageToMask(const sensor_msgs::Image& msg, cv::Mat* mask, const ImageLimits& limits)
{
  if (mask == nullptr)
    return "internal error: no output mask";
  mask->release();
  const std::string bad = checkImage(msg, maskEncodings(), limits);
  if (!bad.empty())
    return bad;
  const EncodingInfo info = encodingInfo(msg.encoding);
  const uint64_t width = msg.width, height = msg.height, step = msg.step;
  try
  {
    // Only read through this header: the message's data is const.
    const cv::Mat src(static_cast<int>(height), static_cast<int>(width), info.cv_type,
                      const_cast<uint8_t*>(msg.data.data()), static_cast<size_t>(step));
    if (!info.binarize)
    {
      src.copyTo(*mask);
      return std::string();
    }
    cv::Mat any_channel;
    if (src.channels() > 1)
    {
      // Channel order (rgb/bgr) and byte order (mono16 big-endian) do not matter for "non-zero". Alpha is
      // not colour: an opaque black background must stay background.
      std::vector<cv::Mat> channels;
      cv::split(src, channels);
      any_channel = channels[0] != 0;
      for (size_t i = 1; i < 3; ++i)
        any_channel |= channels[i] != 0;
    }
    else
    {
      any_channel = src != 0;
    }
    *mask = any_channel;  // cv::compare gives CV_8UC1 0/255
    return std::string();
  }
  catch (const cv::Exception& e)
  {
    mask->release();
    return std::string("OpenCV error while converting: ") + e.what();
  }
  catch (const std::exception& e)
  {
    mask->release();
    return std::string("error while converting: ") + e.what();
  }
}

}  // namespace torso_tracker
