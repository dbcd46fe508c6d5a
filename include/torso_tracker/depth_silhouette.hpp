// Depth front end: a depth image (16UC1 millimetres or 32FC1 metres) -> the 0/255 silhouette of what stands
// in front of a learnt background. ROS-free: OpenCV only.
#pragma once

#include <torso_tracker/binary_morphology.hpp>

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

namespace torso_tracker
{

struct DepthSilhouetteParams
{
  double min_range = 0.4;        ///< [m] nearer valid depths are never foreground (> 0)
  double max_range = 8.0;        ///< [m] farther valid depths are never foreground (> min_range)
  /// Foreground = closer than the background by more than margin_base + margin_quadratic * z^2 [m]: depth
  /// noise and quantisation of structured-light and stereo sensors grow with the square of the distance.
  double margin_base = 0.05;
  double margin_quadratic = 0.006;  ///< [1/m]
  /// The background is learnt from this many frames at the start (every init_stride-th): per pixel the
  /// background_quantile of its valid samples, so a person who moves through the view at the start is
  /// not learnt in (they are closer than the background in fewer than 1 - quantile of the samples).
  int init_frames = 20;
  int init_stride = 2;
  double background_quantile = 0.9;  ///< 0.5 = median .. 1 = farthest valid sample
  /// After learning, the background follows the depth at this rate where the pixel is valid and not
  /// foreground (0 = frozen). Where the depth is farther than the background by the margin (something
  /// that stood there went away), the background takes that depth at once.
  double learning_rate = 0.01;
  /// Pixels never valid while learning (no return from the background): foreground when valid and in range.
  bool unknown_is_foreground = true;
  int open_size = 3;   ///< opening against speckle [px]; 0 or 1 = none
  int close_size = 5;  ///< closing after the opening, fills missing returns on the figure [px]; 0 or 1 = none
  /// Pixels without a return next to the cleaned silhouette (4-neighbours) become foreground: sensors lose
  /// returns at depth edges, so the outline of a figure is mostly holes, and the opening then takes it away.
  /// Off by default: issue 18 asks that invalid pixels are never foreground (held-out 1000-1013 with it on:
  /// box IoU gap 0.064 -> 0.054, 3-D p95 13.6 -> 14.2 cm).
  bool fill_edge_holes = false;
};

/// Empty when the parameters are usable; otherwise what is wrong with them.
std::string validateDepthSilhouetteParams(const DepthSilhouetteParams& p);

/// The depth in metres of one pixel of a CV_16UC1 (millimetre) or CV_32FC1 (metre) image; 0 when invalid
/// (0, NaN, infinite, negative).
inline float depthMetres(const cv::Mat& depth, int row, int col)
{
  if (depth.type() == CV_16UC1)
    return depth.at<uint16_t>(row, col) * 0.001f;
  const float z = depth.at<float>(row, col);
  return (z > 0.0f && z < 1e6f) ? z : 0.0f;  // false for NaN
}

/// Keeps a per-pixel background depth and turns each depth image into a silhouette.
/// Not thread-safe: one instance per stream. No allocation per frame once the background is learnt and
/// the image size stays the same.
class DepthSilhouette
{
public:
  /// Throws std::invalid_argument if `params` fail validateDepthSilhouetteParams().
  explicit DepthSilhouette(const DepthSilhouetteParams& params = DepthSilhouetteParams());

  /// Changes the parameters; init_frames and init_stride changes start learning again. Returns the
  /// validation error and keeps the old parameters when they are invalid.
  std::string setParams(const DepthSilhouetteParams& params);
  const DepthSilhouetteParams& params() const { return params_; }

  /// Feeds one depth image (CV_16UC1 mm or CV_32FC1 m) and writes `silhouette` (CV_8UC1, 255 foreground).
  /// While learning, the background is the farthest valid sample so far. A change of size restarts
  /// learning. Throws std::invalid_argument for an empty image or another type.
  void apply(const cv::Mat& depth, cv::Mat& silhouette);

  void reset();
  bool initialised() const { return initialised_; }
  /// The background depth [m] (CV_32FC1, 0 where unknown).
  const cv::Mat& background() const { return background_; }

private:
  template <typename T>
  void classify(const cv::Mat& depth, float scale);
  template <typename T>
  void sample(const cv::Mat& depth, float scale);
  void finishLearning();
  void clean(cv::Mat& silhouette);

  DepthSilhouetteParams params_;
  cv::Size size_;
  uint64_t frames_ = 0;
  int samples_taken_ = 0;
  bool initialised_ = false;
  cv::Mat samples_;     ///< init_frames rows of width*height floats [m], 0 = invalid (while learning)
  cv::Mat background_;  ///< CV_32FC1 [m], 0 = unknown
  cv::Mat mask_;        ///< CV_8UC1 raw classification
  cv::Mat morph_;       ///< CV_8UC1 scratch of the opening
  cv::Mat invalid_;     ///< CV_8UC1 255 where the depth has no return
  cv::Mat open_kernel_, close_kernel_;
  cv::Mat cross_kernel_;  ///< 3x3 cross: the 4-neighbours of fill_edge_holes
  /// The cleaning on bits (binary_morphology.hpp) when every kernel row is one run (always for ellipses).
  bool bit_cleaning_ = false;
  KernelRuns open_runs_, close_runs_, cross_runs_;
  BitImage bits_[2], invalid_bits_;
  MorphScratch scratch_;
  void cleanBits(cv::Mat& silhouette);
  void cleanOpenCv(cv::Mat& silhouette);
};

}  // namespace torso_tracker
