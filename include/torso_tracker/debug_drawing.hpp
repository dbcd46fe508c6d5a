// The debug image: contour, segments in colours with labels and areas, torso box with confidence,
// matcher search window and a legend. ROS-free; the nodelet only publishes it.
#pragma once

#include <torso_tracker/pipeline.hpp>

namespace torso_tracker
{

/// Draws `result` over the silhouette. Images smaller than 320 px wide are scaled up so text stays
/// readable. Returns a CV_8UC3 (bgr) image.
cv::Mat drawDebugImage(const cv::Mat& silhouette, const FrameResult& result);

}  // namespace torso_tracker
