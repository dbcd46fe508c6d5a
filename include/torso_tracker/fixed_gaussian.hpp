// The pre-processing's Gaussian and threshold where the figure's edge is, bit for bit as OpenCV computes them
// everywhere (issue 16: a cost that follows the figure's outline, not its box).
#pragma once

#include <opencv2/core.hpp>

namespace torso_tracker
{
/// dst = threshold(GaussianBlur(src, w x w, sigma, sigma, BORDER_CONSTANT | BORDER_ISOLATED), t, 255, BINARY),
/// identical to those two OpenCV calls. OpenCV's 8-bit Gaussian is exact fixed-point arithmetic (its kernel
/// sums to one), so where the w x w window is uniform the blur is the pixel itself; the blur is computed only
/// in the band of pixels whose window is not uniform. The kernel is read from cv::GaussianBlur once per
/// (w, sigma) and checked against it; if it cannot be replicated, cv::GaussianBlur is used.
/// src, dst: CV_8UC1 of one size, not the same data; `mask` is a scratch buffer that only grows.
void gaussianThreshold(const cv::Mat& src, cv::Mat& dst, int w, double sigma, int t, cv::Mat& mask);

/// The same bytes for a src whose pixels are all 0 or 255 (the closed silhouette), computed over each row's
/// columns within w / 2 of a figure pixel in its window, 16 pixels a step. False, dst untouched, when the kernel
/// cannot be replicated or t is outside 0..254 (then call gaussianThreshold). Pixels other than 0 and 255 are
/// not detected: the caller knows.
bool gaussianThresholdZeroOr255(const cv::Mat& src, cv::Mat& dst, int w, double sigma, int t);

/// True when gaussianThreshold replicates cv::GaussianBlur for (w, sigma) (else it calls it).
bool gaussianThresholdIsExact(int w, double sigma);
}  // namespace torso_tracker
