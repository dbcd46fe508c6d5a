// The camera front end for offline runs (track_bag --camera): camera image -> silhouette message, with the
// same core stage (BackgroundSubtraction) and parameters (cfg/Silhouette.cfg) as the silhouette nodelet.
#pragma once

#include <torso_tracker/background_subtraction.hpp>

#include <sensor_msgs/Image.h>

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace torso_tracker
{

/// Not thread-safe: one instance per stream.
class CameraFrontEnd
{
public:
  /// Loads the parameter file (keys of config/silhouette.yaml); empty `path`: the cfg defaults.
  /// Returns an empty string or the error.
  std::string configure(const std::string& path);
  const BackgroundSubtractionParams& params() const { return model_.params(); }

  /// The camera image as BGR or grey (bgr8, rgb8, bgra8, rgba8, mono8); empty string or why it is refused.
  static std::string toImage(const sensor_msgs::Image& msg, cv::Mat* image);

  /// Starts the model from the per-pixel median of `frames` (see BackgroundSubtraction::prime).
  void prime(const std::vector<cv::Mat>& frames) { model_.prime(frames); }

  /// One frame: the mono8 0/255 silhouette with the image's header; the raw mask (0/127/255) into `raw` when
  /// given; the camera image as BGR (or grey for mono8, see toImage) into `colour` when given. Empty string, or
  /// why the frame was dropped (then `silhouette` is untouched).
  std::string apply(const sensor_msgs::Image& msg, sensor_msgs::Image* silhouette, cv::Mat* raw = nullptr,
                    cv::Mat* colour = nullptr);

private:
  BackgroundSubtraction model_;
};

}  // namespace torso_tracker
