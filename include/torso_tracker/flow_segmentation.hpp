// Flow discretization (Dey, Giesen, Goswami; thesis 3.5.2, 4.4.2): the inside Delaunay triangles of a
// closed boundary sample, the flow between them, their stable manifolds, and the merged segments.
#pragma once

#include <torso_tracker/types.hpp>

#include <array>
#include <vector>

namespace torso_tracker
{

enum class MergeRule
{
  BallDistance = 0,  ///< merge when ||c1 - c2|| < ratio * max(r1, r2)
  Persistence = 1,   ///< merge when min(r1, r2) < ratio * saddle height (|chord| / 2)
  Narrowing = 2,     ///< not the thesis: cut the triangulation at the body's narrowings and branchings (narrowing_cuts.hpp)
};

/// The Narrowing rule's cuts (narrowing_cuts.hpp). Lengths are relative to the chord that is cut.
struct NarrowingParams
{
  double neck_ratio = 0.6;        ///< a narrowing: the chord is at most this fraction of the widest chord behind it
  double limb_width = 0.85;       ///< a limb's chord is at most this fraction of the thickest ball's diameter
  double elongation = 1.5;        ///< a limb reaches at least this many chord lengths beyond its chord
  double min_part_fraction = 0.02;///< a limb holds at least this fraction of the figure's area
  double max_part_fraction = 0.3; ///< ... and at most this (two legs together; not the upper body)
  double behind = 1.0;            ///< how far behind a chord (in chord lengths) the body's width and a junction are looked for
  double hip_height = 0.45;       ///< legs not cut otherwise: cut the torso's region this far up the figure (0: off)
  double hip_reach = 0.3;         ///< ... when that region reaches lower than this fraction of the figure's height
};

struct SegmentationParams
{
  int num_segments = 6;              ///< k: reduce to at most this many segments
  MergeRule merge_rule = MergeRule::Narrowing;  ///< the thesis: BallDistance (config/thesis.yaml)
  double merge_ratio = 1.05;         ///< ball-centre distance ratio
  double persistence_ratio = 1.5;    ///< r_max / r_saddle threshold for the persistence rule
  double min_area_fraction = 0.01;   ///< segments below this fraction of the figure are folded
  NarrowingParams narrowing;         ///< used by MergeRule::Narrowing
};

/// One inside triangle of the Delaunay triangulation with its flow.
struct FlowTriangle
{
  std::array<cv::Point2f, 3> p;       ///< counter-clockwise corners
  std::array<int, 3> neighbor{{-1, -1, -1}};  ///< inside triangle across the edge opposite p[i], -1 if none
  std::array<int, 3> sample{{-1, -1, -1}};    ///< sample index of each corner
  double area = 0.0;
  double radius = 0.0;                ///< circumradius (measurement only)
  cv::Point2f center;                 ///< circumcentre (measurement only)
  int successor = -1;                 ///< triangle it flows into, -1 for a maximum (sink)
  int root = -1;                      ///< the maximum its flow ends in
};

struct FlowDiscretization
{
  std::vector<FlowTriangle> triangles;  ///< inside triangles only
  std::vector<cv::Point2f> samples;     ///< all boundary samples (curves concatenated)
  int leaks = 0;         ///< obtuse triangles whose longest edge is a boundary edge (made sinks)
  int cycles_broken = 0; ///< flow chains cut by the cycle guard (expected 0)
  int missing_edges = 0; ///< boundary edges that are not Delaunay edges
};

/// Delaunay-triangulates the closed curves, keeps the inside triangles (nesting parity across boundary
/// edges, so holes work) and computes the discrete flow with exact predicates.
FlowDiscretization discretizeFlow(const std::vector<std::vector<cv::Point2f>>& closed_curves);

/// The principal axis of a figure's thick part (its torso), pointing up the image, and its variance ratio.
struct BodyAxis
{
  cv::Point2f axis{0.f, -1.f};
  float elongation = 1.f;  ///< major / minor second moment; 1: no direction
};
BodyAxis thickPartAxis(const FlowDiscretization& flow);

/// Region of each inside triangle after cutting at the body's narrowings and branchings (narrowing_cuts.cpp).
std::vector<int> narrowingRegions(const FlowDiscretization& flow, const NarrowingParams& params);

/// Stable manifolds -> merged (thesis rules) or cut at narrowings -> folded -> at most k segments, sorted by
/// area (largest first), with the links between adjacent segments.
Segmentation segmentFlow(const FlowDiscretization& flow, const SegmentationParams& params);

/// Both steps.
Segmentation segmentCurves(const std::vector<std::vector<cv::Point2f>>& closed_curves,
                           const SegmentationParams& params);

}  // namespace torso_tracker
