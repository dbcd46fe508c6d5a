// Appearance of a figure in the camera image (issue 15): colour histograms of its pixels, one of the upper and
// one of the lower half of its box (shirt and trousers), so tracks of people who cross can tell them apart.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace torso_tracker
{

struct Appearance
{
  static constexpr int kLevels = 4;                            ///< per colour channel
  static constexpr int kBins = kLevels * kLevels * kLevels;    ///< joint B, G, R bins of one half
  static constexpr int kMinPixels = 20;                        ///< a half with fewer pixels is not measured
  std::vector<float> upper;  ///< kBins, sum 1; empty when not measured
  std::vector<float> lower;  ///< kBins, sum 1; empty when not measured
  bool valid() const { return upper.size() == kBins && lower.size() == kBins; }
};

/// The appearance of the figure whose outline is `contour` (image coordinates, filled; the silhouette's zero
/// pixels inside it are left out) in the BGR image `colour` (CV_8UC3, the silhouette's size). Invalid when
/// the image is not CV_8UC3 of that size, the contour is empty or a half has under kMinPixels pixels.
Appearance measureAppearance(const cv::Mat& colour, const cv::Mat& silhouette, const std::vector<cv::Point>& contour);

/// Bhattacharyya distance of two appearances, the mean of their halves': 0 the same colours, 1 no colour in
/// common. Negative when either is invalid.
double appearanceDistance(const Appearance& a, const Appearance& b);

/// A track's appearance learns a new sight slowly: model = (1 - rate) model + rate seen. An invalid model
/// becomes `seen`; an invalid `seen` changes nothing.
void learnAppearance(Appearance& model, const Appearance& seen, double rate);

}  // namespace torso_tracker
