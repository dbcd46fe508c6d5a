// Torso matching (thesis 3.5.3.2, 4.4.3.2): partial Hausdorff distance read from a distance transform
// of the current contour, over a translation search with early rejection and early acceptance.
#pragma once

#include <torso_tracker/work_buffers.hpp>

#include <opencv2/core.hpp>

#include <cstddef>
#include <vector>

namespace torso_tracker
{

/// Distance to the nearest contour pixel, over a region of the image. The distances are those of
/// cv::distanceTransform (DIST_L2, DIST_MASK_PRECISE) of the rasterised contour, i.e. the square root (float) of
/// the exact squared distance to the nearest contour pixel of the region, but computed when first read: the
/// matcher reads a small part of the region (issue 16: its cost follows the search, not the region's area).
class DistanceMap
{
public:
  DistanceMap() = default;
  /// Rasterises the closed contours into `roi` (image coordinates); distances are computed when read.
  void build(const std::vector<std::vector<cv::Point2f>>& contours, const cv::Rect& roi);
  /// Distance at an image pixel; +infinity outside the region.
  float at(int x, int y) const;
  /// The same at region pixel (c, r), inside the region.
  float atRegion(int c, int r) const
  {
    float& d = dist_.ptr<float>(r)[c];
    if (d != d)  // NaN: not computed yet
      d = nearest(c, r);
    return d;
  }
  const cv::Rect& roi() const { return roi_; }
  bool empty() const { return dist_.empty(); }
  /// The CV_32F distances over roi() (row r, column c = image pixel (roi.x + c, roi.y + r)), all computed.
  const cv::Mat& distances() const;
  /// Bytes of the buffers kept from frame to frame.
  std::size_t bufferBytes() const
  {
    return edges_buf_.total() * edges_buf_.elemSize() + dist_buf_.total() * dist_buf_.elemSize();
  }

private:
  float nearest(int c, int r) const;  ///< sqrt of the squared distance to the nearest contour pixel

  cv::Mat edges_;
  mutable cv::Mat dist_;              ///< NaN where not computed yet
  cv::Rect roi_;
  cv::Mat edges_buf_;                 ///< backing storage reused across frames (released when frames stay small)
  cv::Mat dist_buf_;
  BufferShrinkPolicy shrink_;
  std::vector<cv::Point> scratch_;    ///< one contour in ROI pixel coordinates
  std::vector<int> row_start_;        ///< contour pixels of region row r: edge_cols_[row_start_[r] .. row_start_[r + 1])
  std::vector<int> edge_cols_;        ///< their columns, ascending
  bool no_edges_ = true;
};

/// K = ceil(fraction * n), clamped to [1, n] (0 when n == 0).
std::size_t hausdorffRank(double fraction, std::size_t n);

/// K-th ranked distance of the shifted model points, K = ceil(fraction * |model|), equation 3.10.
double partialHausdorff(const DistanceMap& map, const std::vector<cv::Point2f>& model, cv::Point shift,
                        double fraction);

struct MatchResult
{
  cv::Point shift;          ///< best translation
  double distance = -1.0;   ///< its partial Hausdorff distance [px]; -1 when nothing was evaluated
  int evaluated = 0;        ///< translations fully evaluated
  int rejected = 0;         ///< translations rejected early
  bool early_accepted = false;
};

/// Searches translations within `radius` of `predicted`, nearest first. Early rejection prunes a
/// candidate once it cannot beat the best; with `early_accept`, a distance <= accept_distance ends the
/// search. Ties are broken by distance to `predicted`, then by (y, x).
/// An early-accepted shift is then polished by a descent over its 5x5 neighbourhood (strictly better only),
/// since the first shift within accept_distance is biased towards `predicted`.
MatchResult searchTranslation(const DistanceMap& map, const std::vector<cv::Point2f>& model, cv::Point predicted,
                              int radius, double fraction, double accept_distance, bool early_accept = true);

}  // namespace torso_tracker
