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

/// How the torso centre is found in a depth image (tuned on the generator's training seeds 1-10 with
/// scripts/evaluate_depth).
struct TorsoPositionParams
{
  /// [m] the camera sees the front of the torso; its centre lies this far behind the front's median depth
  /// (the torso is 0.2 m deep facing the camera, 0.35 m wide in profile).
  double surface_to_centre = 0.15;
  /// The box row (from its top, in box heights) of the centre (the box reaches a little below the hip line).
  double centre_row = 0.42;
  /// Weight of the torso pixels' mean row against the box row (0 = the box row: on the training seeds the
  /// blend moved the error from the tail to the median, 0.5 with centre_row 0.36: p95 -0.1 cm, median +0.1).
  double centroid_weight = 0.0;
  /// [m] depth samples farther than this behind the front (the 20th percentile of the samples) are the
  /// background seen through or beside the torso: rejected.
  double depth_band = 0.5;
  /// [m] > 0: the surface is the median of the densest window of this width among the samples within
  /// 2 depth_band of the front (the 20th percentile): the torso has the most of them, so an arm held in
  /// front (up to 2 depth_band nearer) is not taken for it, and the background stays rejected; 0: the median
  /// of the front cluster (frontDepth with depth_band). Tuned on training seeds 1-10 (0.08-0.2 all helped):
  /// 3-D p95 12.6 -> 12.0 cm, median 4.6 -> 4.5; held out 1000-1013: p95 13.5 -> 13.1, median 4.0.
  double cluster_width = 0.15;
};

/// The median of the front cluster of depth samples [m]: the samples within `band` behind their 20th
/// percentile (the background behind the torso rejected); 0 when `values` is empty. Reorders `values`.
double frontDepth(std::vector<float>& values, double band);

/// The median of the samples in the densest window `width` wide [m] (the first of equally dense ones); 0
/// when `values` is empty. Sorts `values`.
double densestDepth(std::vector<float>& values, double width);

/// The torso centre. Its depth: densestDepth (cluster_width > 0, within 2 depth_band of the front) or
/// frontDepth of the valid pixels of the torso's segment (`polygon`, input
/// pixels; the box when it has fewer than 3 points) that are also foreground in `silhouette` (CV_8UC1,
/// same size as depth; empty = every pixel), plus surface_to_centre. Its pixel: the mean column of the
/// box's foreground pixels within depth_band of that front, and the centroid_weight blend of their mean
/// row with the box's centre_row. Invalid when there is no such pixel or the intrinsics are degenerate.
TorsoPosition torsoPosition(const cv::Mat& depth, const cv::Mat& silhouette, const std::vector<cv::Point2f>& polygon,
                            const cv::Rect& box, const PinholeIntrinsics& k,
                            const TorsoPositionParams& params = TorsoPositionParams());

}  // namespace torso_tracker
