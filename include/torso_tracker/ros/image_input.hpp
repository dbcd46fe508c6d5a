// sensor_msgs/Image -> the CV_8UC1 silhouette the core expects.
#pragma once

#include <torso_tracker/pipeline.hpp>

#include <sensor_msgs/Image.h>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace torso_tracker
{

/// The image size limits, written once: the core's (PipelineParams) defaults.
struct ImageLimits
{
  int max_side = PipelineParams().max_image_side;      ///< [px]
  long max_pixels = PipelineParams().max_image_pixels;  ///< [px]
};

/// The one check of an incoming image: empty if `msg` has one of `encodings`, a non-zero size within
/// `limits`, a step of at least width * bytes per pixel that is a multiple of the channel size, and exactly
/// step * height bytes of data; otherwise the reason it is refused. Never throws. For every image nodelet.
std::string checkImage(const sensor_msgs::Image& msg, const std::vector<std::string>& encodings,
                       const ImageLimits& limits = ImageLimits());

/// True for the encodings imageToMask accepts: mono8, 8UC1, bgr8, rgb8, bgra8, rgba8, mono16, 16UC1.
bool isSupportedEncoding(const std::string& encoding);

/// Converts `msg` into a CV_8UC1 image in `mask` (its own copy of the data). mono8/8UC1 keep their
/// values (the core thresholds them); the other encodings become 255 where any colour channel (not alpha)
/// is non-zero and 0 elsewhere. Returns an empty string on success; otherwise the reason the image was refused (unsupported
/// encoding, zero size, over the limits, step or data size inconsistent) and `mask` is released.
/// Never throws.
std::string imageToMask(const sensor_msgs::Image& msg, cv::Mat* mask, const ImageLimits& limits = ImageLimits());

}  // namespace torso_tracker
