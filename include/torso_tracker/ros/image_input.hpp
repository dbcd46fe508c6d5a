// sensor_msgs/Image -> the CV_8UC1 silhouette the core expects.
#pragma once

#include <sensor_msgs/Image.h>
#include <opencv2/core.hpp>

#include <string>

namespace torso_tracker
{

struct ImageLimits
{
  int max_side = 8192;             ///< the core's PipelineParams::max_image_side [px]
  long max_pixels = 25000000;      ///< the core's PipelineParams::max_image_pixels [px]
};

/// True for the encodings imageToMask accepts: mono8, 8UC1, bgr8, rgb8, bgra8, rgba8, mono16, 16UC1.
bool isSupportedEncoding(const std::string& encoding);

/// Converts `msg` into a CV_8UC1 image in `mask` (its own copy of the data). mono8/8UC1 keep their
/// values (the core thresholds them); the other encodings become 255 where any colour channel (not alpha)
/// is non-zero and 0 elsewhere. Returns an empty string on success; otherwise the reason the image was refused (unsupported
/// encoding, zero size, over the limits, step or data size inconsistent) and `mask` is released.
/// Never throws.
std::string imageToMask(const sensor_msgs::Image& msg, cv::Mat* mask, const ImageLimits& limits = ImageLimits());

}  // namespace torso_tracker
