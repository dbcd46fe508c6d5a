// One component's outer border, traced as cv::findContours traces it, without its bordered copy of the
// image and its scan of every pixel (issue 16: the torso carving's pieces).
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace torso_tracker
{
/// The outer contour of the 8-connected non-zero pixels of `mask` (CV_8UC1) that hold its first non-zero pixel
/// in raster order: when they are the only non-zero pixels, this is what
/// cv::findContours(mask, RETR_EXTERNAL, CHAIN_APPROX_SIMPLE) returns (the same points from the same start).
/// False, and `out` empty, when mask is all zero or has a non-zero pixel on its first or last row or column
/// (the trace reads every neighbour of the border without bounds checks).
bool outerContour(const cv::Mat& mask, std::vector<cv::Point>& out);

/// cv::findContours(binary, out, RETR_EXTERNAL, CHAIN_APPROX_NONE, offset) of a CV_8UC1 image (non-zero = figure):
/// the same contours, points and order (issue 16: pre-processing's scan, without OpenCV's bordered copy, its
/// threshold and its pixel-by-pixel scan). Suzuki's scan as OpenCV 4.6 runs it in that mode: a bordered copy of
/// 0/1 bytes, border pixels marked 2 or -126 (the pixel's right neighbour is background) by each trace, a new outer
/// border started only where the last marked pixel left of it on its row is not positive (not inside a traced
/// figure), holes not traced; the contours in the reverse order of their start pixels in raster order (OpenCV puts
/// each one first among its siblings).
void externalContours(const cv::Mat& binary, std::vector<std::vector<cv::Point>>& out, cv::Point offset = cv::Point());
}  // namespace torso_tracker
