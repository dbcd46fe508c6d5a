// Curve reconstruction (NN-crust, Dey & Kumar) on CGAL's Delaunay triangulation: an unordered boundary
// sample -> closed curves. Also the Delaunay check for an ordered contour.
#pragma once

#include <opencv2/core.hpp>

#include <utility>
#include <vector>

namespace torso_tracker
{

/// NN-crust edges of an unordered sample, as index pairs (i < j) into `points`, sorted.
std::vector<std::pair<int, int>> nnCrustEdges(const std::vector<cv::Point2f>& points);

/// Closed curves from the NN-crust: every connected component of the crust in which each vertex has
/// degree 2, as ordered loops of points. Open chains and branching components are dropped.
std::vector<std::vector<cv::Point2f>> reconstructCurves(const std::vector<cv::Point2f>& points);

/// Number of edges of the closed loop (i, i+1) that are not edges of the loop points' Delaunay triangulation.
int countNonDelaunayEdges(const std::vector<cv::Point2f>& loop);

}  // namespace torso_tracker
