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
}  // namespace torso_tracker
