#include <torso_tracker/flow_segmentation.hpp>

#include "cgal_types.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <unordered_map>

namespace torso_tracker
{
namespace
{
using cgal::CDT;
using DT = cgal::DelaunayWithFaceInfo;

cv::Point2f toCv(const cgal::Point& p)
{
  return cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y()));
}

// Nesting-level flood fill (what CGAL >= 5.6 calls mark_domain_in_triangulation): from the infinite
// face, crossing a boundary edge increments the level; odd levels are inside.
template <class Tri, class IsBoundary>
void markNesting(Tri& tri, const IsBoundary& is_boundary)
{
  using Face_handle = typename Tri::Face_handle;
  for (auto f = tri.all_faces_begin(); f != tri.all_faces_end(); ++f)
    f->info().nesting = -1;
  std::vector<Face_handle> level_seeds{tri.infinite_face()}, next_seeds, stack;
  for (int level = 0; !level_seeds.empty(); ++level)
  {
    next_seeds.clear();
    for (Face_handle seed : level_seeds)
    {
      if (seed->info().nesting != -1)
        continue;
      seed->info().nesting = level;
      stack.assign(1, seed);
      while (!stack.empty())
      {
        Face_handle f = stack.back();
        stack.pop_back();
        for (int i = 0; i < 3; ++i)
        {
          Face_handle n = f->neighbor(i);
          if (n->info().nesting != -1)
            continue;
          if (is_boundary(f, i))
            next_seeds.push_back(n);
          else
          {
            n->info().nesting = level;
            stack.push_back(n);
          }
        }
      }
    }
    level_seeds.swap(next_seeds);
  }
}

// Circumcentre for measurement. CGAL::circumcenter asserts on a zero denominator, which doubles can give
// for a sliver that the exact predicates still call non-degenerate: fall back to the longest edge's midpoint.
void circumcircle(const cgal::Point& a, const cgal::Point& b, const cgal::Point& c, cv::Point2f& center,
                  double& radius)
{
  const double bx = b.x() - a.x(), by = b.y() - a.y(), cx = c.x() - a.x(), cy = c.y() - a.y();
  const double den = 2.0 * (bx * cy - by * cx);
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const double ux = (cy * b2 - by * c2) / den, uy = (bx * c2 - cx * b2) / den;
  if (den != 0.0 && std::isfinite(ux) && std::isfinite(uy))
  {
    center = cv::Point2f(static_cast<float>(a.x() + ux), static_cast<float>(a.y() + uy));
    radius = std::sqrt(ux * ux + uy * uy);
    return;
  }
  const cgal::Point* e[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
  int longest = 0;
  double best = -1.0;
  for (int i = 0; i < 3; ++i)
  {
    const double d = CGAL::squared_distance(*e[i][0], *e[i][1]);
    if (d > best)
    {
      best = d;
      longest = i;
    }
  }
  center = cv::Point2f(static_cast<float>((e[longest][0]->x() + e[longest][1]->x()) / 2),
                       static_cast<float>((e[longest][0]->y() + e[longest][1]->y()) / 2));
  radius = std::sqrt(best) / 2.0;
}

// Inside triangles and their flow: an obtuse triangle flows across its longest edge (opposite the obtuse
// angle); acute and right triangles are maxima. Decided with the exact predicate CGAL::angle.
template <class Tri, class IsBoundary>
void extractFlow(Tri& tri, const IsBoundary& is_boundary, FlowDiscretization& flow)
{
  markNesting(tri, is_boundary);
  for (auto f = tri.finite_faces_begin(); f != tri.finite_faces_end(); ++f)
  {
    if (f->info().nesting % 2 != 1)
    {
      f->info().index = -1;
      continue;
    }
    f->info().index = static_cast<int>(flow.triangles.size());
    FlowTriangle t;
    for (int i = 0; i < 3; ++i)
    {
      t.p[i] = toCv(f->vertex(i)->point());
      t.sample[i] = f->vertex(i)->info();
    }
    const auto& a = f->vertex(0)->point();
    const auto& b = f->vertex(1)->point();
    const auto& c = f->vertex(2)->point();
    t.area = std::abs(CGAL::area(a, b, c));
    circumcircle(a, b, c, t.center, t.radius);
    flow.triangles.push_back(t);
  }
  for (auto f = tri.finite_faces_begin(); f != tri.finite_faces_end(); ++f)
  {
    const int idx = f->info().index;
    if (idx < 0)
      continue;
    FlowTriangle& t = flow.triangles[idx];
    for (int i = 0; i < 3; ++i)
    {
      const auto n = f->neighbor(i);
      t.neighbor[i] = (!tri.is_infinite(n) && !is_boundary(f, i)) ? n->info().index : -1;
    }
    for (int i = 0; i < 3; ++i)
    {
      if (CGAL::angle(f->vertex((i + 1) % 3)->point(), f->vertex(i)->point(), f->vertex((i + 2) % 3)->point()) ==
          CGAL::OBTUSE)
      {
        if (t.neighbor[i] >= 0)
          t.successor = t.neighbor[i];
        else
          ++flow.leaks;  // would flow out of the shape: the boundary edge is not Gabriel (sparse sampling)
        break;
      }
    }
  }
}

// Roots by following successors, memoised; a chain longer than the triangle count is a cycle (cannot
// happen on a Delaunay triangulation, guarded anyway).
void findRoots(FlowDiscretization& flow)
{
  const int n = static_cast<int>(flow.triangles.size());
  std::vector<int> path;
  for (int s = 0; s < n; ++s)
  {
    if (flow.triangles[s].root >= 0)
      continue;
    path.clear();
    int cur = s;
    while (flow.triangles[cur].root < 0 && flow.triangles[cur].successor >= 0 &&
           static_cast<int>(path.size()) <= n)
    {
      path.push_back(cur);
      cur = flow.triangles[cur].successor;
    }
    if (static_cast<int>(path.size()) > n)
    {
      ++flow.cycles_broken;
      flow.triangles[cur].successor = -1;
    }
    const int root = flow.triangles[cur].root >= 0 ? flow.triangles[cur].root : cur;
    flow.triangles[cur].root = root;
    for (int p : path)
      flow.triangles[p].root = root;
  }
}

// The CDT path: boundary edges missing from the Delaunay triangulation (sparse sampling), duplicate or
// crossing boundary points. Constraints make the boundary explicit.
void discretizeConstrained(const std::vector<std::pair<cgal::Point, int>>& input,
                           const std::vector<std::pair<int, int>>& boundary, FlowDiscretization& flow)
{
  CDT cdt;
  cdt.insert(input.begin(), input.end());
  if (cdt.dimension() < 2)
    return;
  std::vector<CDT::Vertex_handle> handle(flow.samples.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    handle[v->info()] = v;
  // Duplicate samples were merged into one vertex; find it by location.
  for (size_t i = 0; i < handle.size(); ++i)
    if (handle[i] == CDT::Vertex_handle())
    {
      CDT::Locate_type lt;
      int li;
      CDT::Face_handle f = cdt.locate(cgal::Point(flow.samples[i].x, flow.samples[i].y), lt, li);
      if (lt == CDT::VERTEX)
        handle[i] = f->vertex(li);
    }
  for (const auto& [i, j] : boundary)
  {
    const auto a = handle[i], b = handle[j];
    if (a != CDT::Vertex_handle() && b != CDT::Vertex_handle() && a != b)
      cdt.insert_constraint(a, b);
  }
  // Vertices created at constraint intersections carry no sample: give them an index of their own.
  const int known = static_cast<int>(flow.samples.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
  {
    const CDT::Vertex_handle vh = v;
    const int info = vh->info();
    if (info < 0 || info >= known || handle[info] != vh)
    {
      vh->info() = static_cast<int>(flow.samples.size());
      flow.samples.push_back(toCv(vh->point()));
      handle.push_back(vh);
    }
  }
  extractFlow(cdt, [&cdt](CDT::Face_handle f, int i) { return cdt.is_constrained(CDT::Edge(f, i)); }, flow);
}

struct UnionFind
{
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x)
  {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  }
};

// A separating chord between two raw segments (an inside edge whose two triangles have different roots).
struct Chord
{
  int a, b;       // raw segment ids
  double length;  // [px]
  double height;  // saddle height |e|/2 [px]
};
}  // namespace

FlowDiscretization discretizeFlow(const std::vector<std::vector<cv::Point2f>>& closed_curves)
{
  FlowDiscretization flow;
  std::vector<std::pair<cgal::Point, int>> input;
  std::vector<std::pair<int, int>> boundary;  // sample index pairs
  for (const auto& curve : closed_curves)
  {
    const int first = static_cast<int>(flow.samples.size());
    int count = 0;
    for (const auto& p : curve)
    {
      if (!cgal::finitePoint(p.x, p.y))
        continue;
      input.emplace_back(cgal::Point(p.x, p.y), static_cast<int>(flow.samples.size()));
      flow.samples.push_back(p);
      ++count;
    }
    if (count >= 3)
      for (int i = 0; i < count; ++i)
        boundary.emplace_back(first + i, first + (i + 1) % count);
  }
  if (input.size() < 3)
    return flow;

  // Fast path: the plain Delaunay triangulation, when it already contains every boundary edge (the
  // sampling condition holds) and no sample was a duplicate. Then the CDT would be the same triangulation.
  DT dt;
  dt.insert(input.begin(), input.end());
  if (dt.dimension() < 2)
    return flow;
  std::vector<DT::Vertex_handle> handle(flow.samples.size());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    handle[v->info()] = v;
  bool duplicates = static_cast<size_t>(dt.number_of_vertices()) != flow.samples.size();
  std::vector<int> next(flow.samples.size(), -1);
  for (const auto& [i, j] : boundary)
  {
    next[i] = j;
    if (duplicates || !dt.is_edge(handle[i], handle[j]))
      ++flow.missing_edges;
  }
  if (duplicates)
    flow.missing_edges = 0;  // not a sampling problem: counted only for distinct samples
  if (flow.missing_edges == 0 && !duplicates)
  {
    extractFlow(dt,
                [&next, &dt](DT::Face_handle f, int i) {
                  const auto va = f->vertex(DT::ccw(i)), vb = f->vertex(DT::cw(i));
                  if (dt.is_infinite(va) || dt.is_infinite(vb))
                    return false;  // the infinite vertex has no sample index
                  const int a = va->info(), b = vb->info();
                  return next[a] == b || next[b] == a;
                },
                flow);
  }
  else
  {
    discretizeConstrained(input, boundary, flow);
  }
  findRoots(flow);
  return flow;
}

Segmentation segmentFlow(const FlowDiscretization& flow, const SegmentationParams& params)
{
  Segmentation seg;
  seg.missing_delaunay_edges = flow.missing_edges;
  const int n = static_cast<int>(flow.triangles.size());
  if (n == 0)
    return seg;

  // Raw segments: one per maximum (root triangle).
  std::unordered_map<int, int> raw_of_root;
  std::vector<int> raw(n);
  std::vector<int> root_triangle;
  std::vector<double> raw_area;
  for (int i = 0; i < n; ++i)
  {
    const int r = flow.triangles[i].root;
    auto it = raw_of_root.find(r);
    if (it == raw_of_root.end())
    {
      it = raw_of_root.emplace(r, static_cast<int>(root_triangle.size())).first;
      root_triangle.push_back(r);
      raw_area.push_back(0.0);
    }
    raw[i] = it->second;
    raw_area[it->second] += flow.triangles[i].area;
  }
  const int m = static_cast<int>(root_triangle.size());
  seg.raw_segments = m;
  double total_area = std::accumulate(raw_area.begin(), raw_area.end(), 0.0);

  // Separating chords, the longest per pair of raw segments.
  std::map<std::pair<int, int>, Chord> chords;
  for (int i = 0; i < n; ++i)
    for (int e = 0; e < 3; ++e)
    {
      const int j = flow.triangles[i].neighbor[e];
      if (j <= i || raw[i] == raw[j])
        continue;
      const auto& t = flow.triangles[i];
      const double len = cv::norm(t.p[(e + 1) % 3] - t.p[(e + 2) % 3]);
      const auto key = std::minmax(raw[i], raw[j]);
      auto it = chords.find(key);
      if (it == chords.end() || it->second.length < len)
        chords[key] = Chord{key.first, key.second, len, len / 2.0};
    }

  // Merge adjacent manifolds whose maxima are close (pluggable rule).
  UnionFind uf(m);
  std::vector<double> area = raw_area;
  std::vector<int> ball(m);  // representative maximum: the larger ball
  std::iota(ball.begin(), ball.end(), 0);
  auto unite = [&](int a, int b) {
    a = uf.find(a);
    b = uf.find(b);
    if (a == b)
      return;
    if (area[a] < area[b])
      std::swap(a, b);
    uf.parent[b] = a;
    area[a] += area[b];
    if (flow.triangles[root_triangle[ball[b]]].radius > flow.triangles[root_triangle[ball[a]]].radius)
      ball[a] = ball[b];
  };
  for (const auto& [key, c] : chords)
  {
    const FlowTriangle& ta = flow.triangles[root_triangle[c.a]];
    const FlowTriangle& tb = flow.triangles[root_triangle[c.b]];
    bool merge = false;
    if (params.merge_rule == MergeRule::BallDistance)
      merge = cv::norm(ta.center - tb.center) < params.merge_ratio * std::max(ta.radius, tb.radius);
    else
      merge = std::min(ta.radius, tb.radius) < params.persistence_ratio * c.height;
    if (merge)
      unite(c.a, c.b);
  }

  // Fold: first everything under the minimum area, then the smallest until k remain. A segment always
  // goes to the neighbour across its longest shared chord.
  auto foldOnce = [&](bool only_small) {
    std::map<int, std::pair<double, int>> best_chord;  // group -> (length, neighbour group)
    for (const auto& [key, c] : chords)
    {
      const int a = uf.find(c.a), b = uf.find(c.b);
      if (a == b)
        continue;
      for (auto [x, y] : {std::make_pair(a, b), std::make_pair(b, a)})
      {
        auto it = best_chord.find(x);
        if (it == best_chord.end() || it->second.first < c.length)
          best_chord[x] = {c.length, y};
      }
    }
    int victim = -1;
    for (const auto& [g, ch] : best_chord)
      if (victim < 0 || area[g] < area[victim] || (area[g] == area[victim] && g < victim))
        victim = g;
    if (victim < 0)
      return false;
    if (only_small && area[victim] >= params.min_area_fraction * total_area)
      return false;
    unite(victim, best_chord[victim].second);
    return true;
  };
  while (foldOnce(true))
  {
  }
  auto groupCount = [&]() {
    int c = 0;
    for (int i = 0; i < m; ++i)
      c += uf.find(i) == i;
    return c;
  };
  const int k = std::max(params.num_segments, 1);
  while (groupCount() > k && foldOnce(false))
  {
  }

  // Build the output segments.
  std::map<int, int> out_index;
  for (int i = 0; i < m; ++i)
    if (uf.find(i) == i)
    {
      out_index[i] = static_cast<int>(seg.segments.size());
      Segment s;
      const FlowTriangle& max_t = flow.triangles[root_triangle[ball[i]]];
      s.ball_center = max_t.center;
      s.ball_radius = static_cast<float>(max_t.radius);
      seg.segments.push_back(s);
    }
  std::vector<int> tri_segment(n);
  std::vector<cv::Point2f> box_min(seg.segments.size(), cv::Point2f(1e30f, 1e30f));
  std::vector<cv::Point2f> box_max(seg.segments.size(), cv::Point2f(-1e30f, -1e30f));
  std::vector<cv::Point2d> moment(seg.segments.size(), cv::Point2d(0, 0));
  std::vector<cv::Point2d> moment2(seg.segments.size(), cv::Point2d(0, 0));  // integral of x^2, y^2
  for (int i = 0; i < n; ++i)
  {
    const int s = out_index[uf.find(raw[i])];
    tri_segment[i] = s;
    const FlowTriangle& t = flow.triangles[i];
    seg.segments[s].area += t.area;
    const cv::Point2f c = (t.p[0] + t.p[1] + t.p[2]) / 3.f;
    moment[s] += cv::Point2d(c.x, c.y) * t.area;
    // Second moment of a triangle: A/6 (x1^2 + x2^2 + x3^2 + x1 x2 + x1 x3 + x2 x3), same for y.
    const auto sq = [](double a, double b, double c) { return a * a + b * b + c * c + a * b + a * c + b * c; };
    moment2[s] += cv::Point2d(sq(t.p[0].x, t.p[1].x, t.p[2].x), sq(t.p[0].y, t.p[1].y, t.p[2].y)) * (t.area / 6.0);
    for (const auto& p : t.p)
    {
      box_min[s] = cv::Point2f(std::min(box_min[s].x, p.x), std::min(box_min[s].y, p.y));
      box_max[s] = cv::Point2f(std::max(box_max[s].x, p.x), std::max(box_max[s].y, p.y));
    }
  }
  // Outline: the directed boundary edges of each segment's triangles, chained into loops; the loop of
  // largest area is the outline. Boundary samples: corners of its edges that lie on the figure boundary.
  std::vector<std::multimap<int, int>> next(seg.segments.size());
  std::vector<std::vector<char>> has_sample(seg.segments.size());
  for (int i = 0; i < n; ++i)
  {
    const FlowTriangle& t = flow.triangles[i];
    const int s = tri_segment[i];
    const bool ccw = (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]) > 0.f;
    for (int e = 0; e < 3; ++e)
    {
      const int j = t.neighbor[e];
      if (j >= 0 && tri_segment[j] == s)
        continue;
      int a = t.sample[(e + 1) % 3], b = t.sample[(e + 2) % 3];
      if (!ccw)
        std::swap(a, b);
      next[s].emplace(a, b);
      if (j < 0)
      {
        auto& hs = has_sample[s];
        if (hs.empty())
          hs.assign(flow.samples.size(), 0);
        hs[a] = hs[b] = 1;
      }
    }
  }
  for (size_t s = 0; s < seg.segments.size(); ++s)
  {
    Segment& out = seg.segments[s];
    out.centroid = out.area > 0 ? cv::Point2f(static_cast<float>(moment[s].x / out.area),
                                              static_cast<float>(moment[s].y / out.area))
                                : out.ball_center;
    out.box = cv::Rect2f(box_min[s], box_max[s]);
    if (out.area > 0)
    {
      // A uniform w x h rectangle has sigma = w / sqrt(12): centroid +- sqrt(3) sigma gives it back exactly.
      const double sx = std::sqrt(std::max(0.0, moment2[s].x / out.area - double(out.centroid.x) * out.centroid.x));
      const double sy = std::sqrt(std::max(0.0, moment2[s].y / out.area - double(out.centroid.y) * out.centroid.y));
      const float hx = static_cast<float>(std::sqrt(3.0) * sx), hy = static_cast<float>(std::sqrt(3.0) * sy);
      out.core_box = cv::Rect2f(out.centroid.x - hx, out.centroid.y - hy, 2 * hx, 2 * hy) & out.box;
    }
    auto edges = next[s];
    double best_area = -1.0;
    while (!edges.empty())
    {
      std::vector<cv::Point2f> loop;
      auto it = edges.begin();
      const int start = it->first;
      int cur = start;
      while (it != edges.end())
      {
        loop.push_back(flow.samples[cur]);
        const int nxt = it->second;
        edges.erase(it);
        cur = nxt;
        if (cur == start)
          break;
        it = edges.find(cur);
      }
      const double a = loop.size() >= 3 ? std::abs(cv::contourArea(loop)) : 0.0;
      if (a > best_area)
      {
        best_area = a;
        out.outline = std::move(loop);
      }
    }
    if (!has_sample[s].empty())
      for (size_t v = 0; v < flow.samples.size(); ++v)
        if (has_sample[s][v])
          out.samples.push_back(flow.samples[v]);
  }
  std::stable_sort(seg.segments.begin(), seg.segments.end(),
                   [](const Segment& a, const Segment& b) { return a.area > b.area; });
  seg.figure_area = total_area;
  return seg;
}

Segmentation segmentCurves(const std::vector<std::vector<cv::Point2f>>& closed_curves,
                           const SegmentationParams& params)
{
  Segmentation seg = segmentFlow(discretizeFlow(closed_curves), params);
  seg.contours = closed_curves;
  return seg;
}

}  // namespace torso_tracker
