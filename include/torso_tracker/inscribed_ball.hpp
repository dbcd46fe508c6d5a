// The largest ball inside a mask as the torso carving measures it: the maximum of OpenCV's 5x5 chamfer
// distance transform and where it first occurs, without the transform's image (issue 16).
#pragma once

#include <opencv2/core.hpp>

namespace torso_tracker
{
struct InscribedBall
{
  cv::Point at;        ///< first pixel in raster order holding the maximum
  float radius = 0.f;  ///< the maximum distance
};

/// Identical to cv::distanceTransform(mask, dist, DIST_L2, DIST_MASK_5) followed by cv::minMaxLoc(dist): the
/// same integer two-pass chamfer (weights 1, 1.4, 2.1969 in 16.16 fixed point, pixels outside the image not
/// background), but only the maximum and its first position are kept. The pass works in a per-thread buffer
/// that is kept between calls (small masks only), so no image is allocated. mask: CV_8UC1, non-zero inside.
InscribedBall inscribedBall(const cv::Mat& mask);
}  // namespace torso_tracker
