// Synthetic silhouette images in every encoding, for the ROS-layer tests.
#pragma once

#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <string>
#include <vector>

namespace torso_tracker
{
namespace test
{

/// A standing figure (head, torso, arms, legs) in white on black, CV_8UC1.
inline cv::Mat drawFigure(int width = 160, int height = 120, int dx = 0)
{
  cv::Mat img = cv::Mat::zeros(height, width, CV_8UC1);
  const int cx = width / 2 + dx;
  const double s = height / 120.0;
  auto px = [s](double v) { return static_cast<int>(v * s); };
  cv::circle(img, {cx, px(18)}, px(9), 255, cv::FILLED);                                       // head
  cv::rectangle(img, cv::Rect(cx - px(14), px(28), px(28), px(40)), 255, cv::FILLED);          // torso
  cv::line(img, {cx - px(14), px(32)}, {cx - px(32), px(62)}, 255, std::max(1, px(7)));         // arms
  cv::line(img, {cx + px(14), px(32)}, {cx + px(32), px(62)}, 255, std::max(1, px(7)));
  cv::line(img, {cx - px(8), px(66)}, {cx - px(14), px(112)}, 255, std::max(1, px(9)));         // legs
  cv::line(img, {cx + px(8), px(66)}, {cx + px(14), px(112)}, 255, std::max(1, px(9)));
  return img;
}

inline const std::vector<std::string>& supportedEncodings()
{
  namespace e = sensor_msgs::image_encodings;
  static const std::vector<std::string> encodings = {e::MONO8, e::TYPE_8UC1, e::BGR8,  e::RGB8,
                                                     e::BGRA8, e::RGBA8,     e::MONO16, e::TYPE_16UC1};
  return encodings;
}

/// `mask` (CV_8UC1, 0 = background) as a message of `encoding`, with `padding` extra bytes per row.
/// Colour encodings put the figure in one colour channel only (0 = first, 1, 2) and an opaque alpha;
/// 16-bit encodings scale 255 -> 65535 and honour `big_endian`.
inline sensor_msgs::Image toImageMsg(const cv::Mat& mask, const std::string& encoding, int padding = 0,
                                     int colour_channel = 1, bool big_endian = false)
{
  namespace e = sensor_msgs::image_encodings;
  sensor_msgs::Image msg;
  msg.header.frame_id = "camera";
  msg.header.stamp.fromSec(1.0);
  msg.width = static_cast<uint32_t>(mask.cols);
  msg.height = static_cast<uint32_t>(mask.rows);
  msg.encoding = encoding;
  msg.is_bigendian = big_endian ? 1 : 0;
  int channels = 1, bytes = 1;
  if (encoding == e::BGR8 || encoding == e::RGB8)
    channels = 3;
  else if (encoding == e::BGRA8 || encoding == e::RGBA8)
    channels = 4;
  else if (encoding == e::MONO16 || encoding == e::TYPE_16UC1)
    bytes = 2;
  msg.step = static_cast<uint32_t>(mask.cols * channels * bytes + padding);
  msg.data.assign(static_cast<size_t>(msg.step) * msg.height, 0xAB);  // padding bytes are garbage on purpose
  for (int y = 0; y < mask.rows; ++y)
  {
    uint8_t* row = msg.data.data() + static_cast<size_t>(y) * msg.step;
    for (int x = 0; x < mask.cols; ++x)
    {
      const uint8_t v = mask.at<uint8_t>(y, x);
      if (bytes == 2)
      {
        const uint16_t w = static_cast<uint16_t>(v) * 257;
        row[2 * x] = big_endian ? static_cast<uint8_t>(w >> 8) : static_cast<uint8_t>(w & 0xFF);
        row[2 * x + 1] = big_endian ? static_cast<uint8_t>(w & 0xFF) : static_cast<uint8_t>(w >> 8);
      }
      else if (channels == 1)
      {
        row[x] = v;
      }
      else
      {
        for (int c = 0; c < channels; ++c)
          row[channels * x + c] = c == 3 ? 255 : (c == colour_channel ? v : 0);
      }
    }
  }
  return msg;
}

}  // namespace test
}  // namespace torso_tracker
