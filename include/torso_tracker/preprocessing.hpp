// Pre-processing (thesis 3.5.1, 4.4.1): silhouette image -> clean mask -> figure contour or edge sample.
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <vector>

namespace torso_tracker
{

enum class PreprocessMode
{
  Contour = 0,    ///< close, fill holes, findContours on the largest component (ordered contour)
  ThesisDoG = 1,  ///< the thesis path: smooth, close, threshold, difference of Gaussians (unordered edge pixels)
};

struct PreprocessParams
{
  PreprocessMode mode = PreprocessMode::Contour;
  double sigma = 1.5;         ///< Gaussian smoothing [px]; >= 1.0 also closes first (thesis 4.4.1.4)
  int morph_size = 3;         ///< W_m, side of the square closing element [px]; 0 or 1 = none (thesis 5)
  int threshold = 80;         ///< t, intensity threshold after smoothing (0..255)
  double dog_delta = 0.5;     ///< second Gaussian of the DoG has sigma + delta (thesis 4.4.1.4)
  double min_figure_area = 60.0;  ///< components smaller than this are noise [px^2]
  int roi_margin = 8;         ///< margin around the figure's bounding box that later stages work in [px]
};

struct PreprocessResult
{
  cv::Mat mask;                         ///< ThesisDoG mode: the filled figure (0/255) over mask_roi; else empty
  cv::Rect mask_roi;                    ///< where `mask` lies in the input image
  std::vector<cv::Point> outer_contour; ///< Contour mode: the largest component's outer boundary, ordered
  std::vector<cv::Point2f> edge_points; ///< ThesisDoG mode: edge pixels (unordered point sample)
  cv::Rect figure_box;                  ///< bounding box of the figure; empty when none
  bool has_figure() const { return figure_box.area() > 0; }
};

/// Turns an 8-bit single-channel silhouette (non-zero = figure after thresholding) into the figure's
/// mask and boundary sample. Never throws for a valid CV_8UC1 image; an empty result means no figure.
PreprocessResult preprocess(const cv::Mat& silhouette, const PreprocessParams& params);

/// Several people (thesis 6.3.1): every connected component of at least max(min_figure_area,
/// min_fraction * the largest component's area) is a figure, largest first, at most max_figures of them.
/// `people`: where figures are expected (the tracks' predicted centroids). A component whose box holds two of
/// them is cut between them at its thinnest column when that column has at most max_bridge * the component's
/// height figure pixels (hands touching, an arm on a shoulder): two people, not one blob.
/// preprocess() is the first figure without any cut. `min_image_fraction`: a component must also cover this
/// fraction of the image's pixels (a size that does not depend on who else is in view).
std::vector<PreprocessResult> preprocessFigures(const cv::Mat& silhouette, const PreprocessParams& params,
                                               int max_figures, double min_fraction,
                                               const std::vector<cv::Point2f>& people, double max_bridge,
                                               double min_image_fraction = 0.0);

/// cv::boundingRect of an 8-bit single-channel image (the box of its non-zero pixels; an empty Rect when there
/// are none), scanning 16 bytes a step and, between the first and last non-zero rows, only the columns outside
/// the box found so far.
cv::Rect nonZeroBounds(const cv::Mat& image);

/// Bytes held by the calling thread's preprocessing work buffers (kept from frame to frame, released after a
/// run of much smaller frames: work_buffers.hpp).
std::size_t preprocessWorkBufferBytes();

}  // namespace torso_tracker
