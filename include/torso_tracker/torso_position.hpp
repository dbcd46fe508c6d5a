// The torso in 3-D: its centre and size in the depth camera's optical frame from the torso segment's pixels
// of a depth image. ROS-free: OpenCV only.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace torso_tracker
{

/// Pinhole intrinsics of a rectified depth image [px].
struct PinholeIntrinsics
{
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

/// The 3-D point [m, optical frame: x right, y down, z forward] seen at pixel (u, v) at depth z (pinhole
/// back-projection: x = (u - cx) z / fx, y = (v - cy) z / fy).
cv::Point3d deprojectPixel(const cv::Point2d& pixel, double z, const PinholeIntrinsics& k);

/// The median depth [m] of the valid pixels of `depth` (CV_16UC1 mm or CV_32FC1 m) where `mask` (CV_8UC1,
/// same size) is non-zero, inside `roi`; 0 when there is none. Robust against edge pixels that see the
/// background and against holes.
double medianDepth(const cv::Mat& depth, const cv::Mat& mask, const cv::Rect& roi);

struct TorsoPosition
{
  bool valid = false;
  cv::Point3d centre;     ///< [m] optical frame
  double width = 0.0;     ///< [m] the torso box's width at the centre's depth
  double height = 0.0;    ///< [m]
};

/// [m] the camera sees the front of the torso; its centre lies about this far behind the median depth of
/// the front (0.15: tuned on the generator's training seeds 1-10 with scripts/evaluate_depth; the torso is
/// 0.2 m deep facing the camera, 0.35 m wide in profile).
constexpr double kTorsoSurfaceToCentre = 0.15;
/// The torso centre's row in the tracker's torso box, from its top (0.42: tuned on the training seeds; the
/// box reaches a little below the hip line, so its middle is ~4 cm low).
constexpr double kTorsoCentreRow = 0.42;

/// The torso centre: the box's point (centre column, centre_row of its height) deprojected at the median depth of the valid pixels of the torso's
/// segment (`polygon`, input pixels; the box when it has fewer than 3 points) that are also foreground in
/// `silhouette` (CV_8UC1, same size as depth; empty = every pixel), plus `surface_to_centre`.
/// Invalid when there is no such pixel or the intrinsics are degenerate.
TorsoPosition torsoPosition(const cv::Mat& depth, const cv::Mat& silhouette, const std::vector<cv::Point2f>& polygon,
                            const cv::Rect& box, const PinholeIntrinsics& k,
                            double surface_to_centre = kTorsoSurfaceToCentre,
                            double centre_row = kTorsoCentreRow);

}  // namespace torso_tracker
