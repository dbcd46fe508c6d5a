// CGAL types shared by the reconstruction and flow stages (private to the core).
#pragma once

#include <cmath>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace torso_tracker
{
namespace cgal
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;

// Plain Delaunay triangulation with a sample index per vertex (reconstruction).
using DVb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using DTds = CGAL::Triangulation_data_structure_2<DVb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, DTds>;

struct FaceInfo
{
  int nesting = -1;  // -1: not visited
  int index = -1;    // index into the inside-triangle array
};

// Delaunay triangulation with face info: the flow's fast path when every boundary edge is Delaunay.
using FFb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using FTds = CGAL::Triangulation_data_structure_2<DVb, FFb>;
using DelaunayWithFaceInfo = CGAL::Delaunay_triangulation_2<K, FTds>;

// Constrained Delaunay triangulation: boundary edges are constraints, so inside/outside is decided by
// crossing them (nesting parity) and flow never crosses the boundary.
using CVb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using CFbInfo = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using CFb = CGAL::Constrained_triangulation_face_base_2<K, CFbInfo>;
using CTds = CGAL::Triangulation_data_structure_2<CVb, CFb>;
// Exact_predicates_tag: noisy reconstructed curves may touch; intersections are then constructed.
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, CTds, CGAL::Exact_predicates_tag>;

inline bool finitePoint(float x, float y)
{
  return std::isfinite(x) && std::isfinite(y) && std::abs(x) < 1e7f && std::abs(y) < 1e7f;
}
}  // namespace cgal
}  // namespace torso_tracker
