// Value types passed between the stages of the ROS-free core:
// image -> mask -> contour -> segments -> torso. Each stage returns one of these.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace torso_tracker
{

/// One flow-discretization segment (a union of stable manifolds), in input-image pixels.
struct Segment
{
  double area = 0.0;                    ///< sum of its inside triangles' areas [px^2]
  std::vector<cv::Point2f> outline;     ///< boundary of its triangles, ordered, closed implicitly (last->first)
  std::vector<cv::Point2f> samples;     ///< the contour samples that belong to it
  cv::Point2f centroid;                 ///< area-weighted centroid of its triangles
  cv::Rect2f box;                       ///< axis-aligned bounding box of its triangles
  cv::Rect2f core_box;                  ///< equivalent rectangle of its area: centroid +- sqrt(3) sigma per axis
  cv::Point2f ball_center;              ///< centre of its maximal Delaunay ball (the segment's maximum)
  float ball_radius = 0.f;              ///< radius of that ball [px]
  std::string label;                    ///< "torso", "" when not known
};

/// Two adjacent segments and the longest chord they share (indices into Segmentation::segments, a < b).
struct SegmentLink
{
  int a = -1, b = -1;
  cv::Point2f p, q;     ///< the chord's end points (on the figure's boundary)
  float length = 0.f;   ///< [px]
};

/// Result of segmenting one figure. Segments are sorted by area, largest first.
struct Segmentation
{
  std::vector<Segment> segments;
  std::vector<SegmentLink> links;  ///< adjacency of the segments (a tree for a simple contour)
  std::vector<std::vector<cv::Point2f>> contours;  ///< the sampled closed contours (outer first)
  double figure_area = 0.0;     ///< area of the figure's polygon(s) [px^2]
  cv::Rect figure_box;          ///< bounding box of the figure (empty when no figure)
  int raw_segments = 0;         ///< number of stable manifolds before merging
  int missing_delaunay_edges = 0;  ///< contour edges that were not Delaunay edges after resampling
  double sample_scale = 1.0;    ///< the contour's spacing / sample_spacing (> 1: a figure above reference_height)
  /// The figure's thick part (triangles whose circumradius is at least kThickRadius of the largest: the torso,
  /// not the limbs): its area's principal axis as a unit vector pointing up (y < 0), and the ratio of its
  /// major to its minor variance (1: round, no direction).
  cv::Point2f body_axis{0.f, -1.f};
  float body_elongation = 1.f;
  bool has_figure() const { return !segments.empty(); }
};

/// The tracker's answer for one frame.
struct TorsoEstimate
{
  bool valid = false;           ///< false: no torso this frame (box empty, confidence 0)
  cv::Rect2f box;               ///< torso box in input pixels
  float confidence = 0.f;       ///< 0..1: the calibrated probability that box has IoU >= 0.5 with the true torso
                                ///< (confidence.hpp); with TrackerMethod::Thesis the thesis's area confidence
  float area_confidence = 0.f;  ///< the thesis's confidence (area confidence eq. 3.6, combine, match, hold)
  int segment_index = -1;       ///< index into Segmentation::segments, -1 when combined or synthesised
  std::vector<cv::Point2f> vertices;  ///< the torso's contour vertices (inside the box)
  std::string source;           ///< "init", "largest", "combined", "matched", "held", "none"
  double match_distance = -1.0; ///< partial Hausdorff distance of the accepted match [px], -1 if none
  cv::Rect search_window;       ///< translations searched by the matcher, in image pixels (empty if none)
  bool reset = false;           ///< the tracker was reset before this frame
};

}  // namespace torso_tracker
