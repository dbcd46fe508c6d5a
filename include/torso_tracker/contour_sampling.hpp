// Contour sampling: an ordered pixel contour -> evenly spaced, lightly smoothed samples for the triangulation.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace torso_tracker
{

struct SamplingParams
{
  double spacing = 3.0;         ///< arc-length distance between samples [px] (for figures up to reference_height)
  double reference_height = 240.0;  ///< a taller figure is sampled as if it were this tall: its spacing grows with
                                    ///< its height, so its cost follows its shape, not its pixels [px]; 0 = off
  double smoothing_sigma = 1.0; ///< 1-D Gaussian on the pixel chain before resampling [px]; 0 = none
  int max_samples = 4000;       ///< upper bound; the spacing grows to respect it
  bool densify = false;         ///< resample at half the spacing when boundary edges are not Delaunay edges
                                ///< (else they are constrained); doubles the cost on most real frames
};

/// The spacing a figure `figure_height` px tall is sampled at: params.spacing, times figure_height /
/// reference_height for a figure taller than reference_height.
double figureSpacing(const SamplingParams& params, double figure_height);

/// Resamples a closed pixel chain at uniform arc length (figureSpacing of its height). Returns an ordered closed loop (last -> first
/// implied) without duplicate points; fewer than 3 points when the contour is degenerate.
std::vector<cv::Point2f> sampleContour(const std::vector<cv::Point>& contour, const SamplingParams& params);

/// Same on an already sub-pixel loop (used when a denser resampling is needed).
std::vector<cv::Point2f> resampleLoop(const std::vector<cv::Point2f>& loop, double spacing, int max_samples);

}  // namespace torso_tracker
