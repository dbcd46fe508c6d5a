// The debug image: contour, segments in colours with labels and areas, torso box with confidence,
// matcher search window and a legend. ROS-free; the nodelet only publishes it.
#pragma once

#include <torso_tracker/pipeline.hpp>

#include <string>
#include <vector>

namespace torso_tracker
{

/// Draws `result` over the silhouette. Images smaller than 320 px wide are scaled up so text stays
/// readable. Returns a CV_8UC3 (bgr) image.
cv::Mat drawDebugImage(const cv::Mat& silhouette, const FrameResult& result);

/// The same drawing into an image kept from frame to frame (no allocation once its size is known, the legend
/// laid out once). The returned image is reused by the next draw() unless the caller still holds a copy of it.
class DebugDrawer
{
public:
  const cv::Mat& draw(const cv::Mat& silhouette, const FrameResult& result);

private:
  cv::Mat small_;      ///< backdrop and fills at the silhouette's size
  cv::Mat labels_;     ///< segment index + 1 per pixel of a figure's box (fills)
  cv::Mat img_;        ///< the scaled image returned
  std::vector<int> columns_;  ///< source column of each image column
  cv::Mat legend_;     ///< the rendered legend, for legend_key_ and legend_width_
  std::string legend_key_;
};

}  // namespace torso_tracker
