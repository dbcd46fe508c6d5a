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
  stack.reserve(static_cast<size_t>(tri.tds().number_of_faces()));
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

// CGAL::angle(p, q, r) == OBTUSE, the sign of (p - q) . (r - q): decided in doubles when the dot product is
// farther from 0 than its rounding error can be (three differences, two products, a sum: under 4 units of
// 2^-53 of |terms|, bounded by 1e-15), else by CGAL's exact predicate.
bool obtuse(const cgal::Point& p, const cgal::Point& q, const cgal::Point& r)
{
  const double ax = p.x() - q.x(), ay = p.y() - q.y(), bx = r.x() - q.x(), by = r.y() - q.y();
  const double xx = ax * bx, yy = ay * by, dot = xx + yy, terms = std::abs(xx) + std::abs(yy);
  if (terms > 1e-250 && terms < 1e250 && std::abs(dot) > 1e-15 * terms)
    return dot < 0.0;
  return CGAL::angle(p, q, r) == CGAL::OBTUSE;
}

// Inside triangles and their flow: an obtuse triangle flows across its longest edge (opposite the obtuse
// angle); acute and right triangles are maxima. Decided exactly (obtuse()).
template <class Tri, class IsBoundary>
void extractFlow(Tri& tri, const IsBoundary& is_boundary, FlowDiscretization& flow)
{
  markNesting(tri, is_boundary);
  flow.triangles.reserve(static_cast<size_t>(tri.tds().number_of_faces()));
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
      if (obtuse(f->vertex((i + 1) % 3)->point(), f->vertex(i)->point(), f->vertex((i + 2) % 3)->point()))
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

}  // namespace

FlowDiscretization discretizeFlow(const std::vector<std::vector<cv::Point2f>>& closed_curves)
{
  FlowDiscretization flow;
  std::vector<std::pair<cgal::Point, int>> input;
  std::vector<std::pair<int, int>> boundary;  // sample index pairs
  size_t points = 0;
  for (const auto& curve : closed_curves)
    points += curve.size();
  input.reserve(points);
  boundary.reserve(points);
  flow.samples.reserve(points);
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

namespace
{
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

// A separating chord between two groups of triangles (an inside edge whose two triangles are in different groups).
struct Chord
{
  int a, b;       // group ids
  double length;  // [px]
  double height;  // saddle height |e|/2 [px]
};

// Groups of triangles that segmentation starts from (raw stable manifolds or narrowing regions), each with the
// triangle of its largest maximal ball.
struct Groups
{
  std::vector<int> of_triangle;
  std::vector<double> area;
  std::vector<int> ball;  // triangle index
};

// One group per maximum (root triangle): the raw stable manifolds.
Groups rawManifolds(const FlowDiscretization& flow)
{
  Groups g;
  std::unordered_map<int, int> of_root;
  g.of_triangle.resize(flow.triangles.size());
  for (size_t i = 0; i < flow.triangles.size(); ++i)
  {
    const int r = flow.triangles[i].root;
    auto it = of_root.find(r);
    if (it == of_root.end())
    {
      it = of_root.emplace(r, static_cast<int>(g.ball.size())).first;
      g.ball.push_back(r);
      g.area.push_back(0.0);
    }
    g.of_triangle[i] = it->second;
    g.area[it->second] += flow.triangles[i].area;
  }
  return g;
}

// The number of raw manifolds: of roots, each its own root (findRoots).
int manifoldCount(const FlowDiscretization& flow)
{
  int n = 0;
  for (size_t i = 0; i < flow.triangles.size(); ++i)
    n += flow.triangles[i].root == static_cast<int>(i);
  return n;
}

// Groups given per triangle (ids 0..n-1): areas, and as ball the largest maximum (any triangle if none).
Groups groupsOf(const FlowDiscretization& flow, std::vector<int> of_triangle)
{
  Groups g;
  const int n = of_triangle.empty() ? 0 : *std::max_element(of_triangle.begin(), of_triangle.end()) + 1;
  g.area.assign(n, 0.0);
  g.ball.assign(n, -1);
  for (size_t i = 0; i < of_triangle.size(); ++i)
  {
    const int k = of_triangle[i];
    const FlowTriangle& t = flow.triangles[i];
    g.area[k] += t.area;
    const int b = g.ball[k];
    const bool is_max = t.successor < 0, b_max = b >= 0 && flow.triangles[b].successor < 0;
    if (b < 0 || (is_max && !b_max) || (is_max == b_max && t.radius > flow.triangles[b].radius))
      g.ball[k] = static_cast<int>(i);
  }
  g.of_triangle = std::move(of_triangle);
  return g;
}

// The longest separating chord of each adjacent pair of groups.
std::map<std::pair<int, int>, Chord> separatingChords(const FlowDiscretization& flow, const std::vector<int>& group)
{
  std::map<std::pair<int, int>, Chord> chords;
  for (size_t i = 0; i < flow.triangles.size(); ++i)
    for (int e = 0; e < 3; ++e)
    {
      const FlowTriangle& t = flow.triangles[i];
      const int j = t.neighbor[e];
      if (j <= static_cast<int>(i) || group[i] == group[j])
        continue;
      const double len = cv::norm(t.p[(e + 1) % 3] - t.p[(e + 2) % 3]);
      const auto key = std::minmax(group[i], group[j]);
      auto it = chords.find(key);
      if (it == chords.end() || it->second.length < len)
        chords[key] = Chord{key.first, key.second, len, len / 2.0};
    }
  return chords;
}

// Union-find over groups that keeps each union's area and its largest ball.
class GroupMerger
{
public:
  GroupMerger(const FlowDiscretization& flow, Groups groups)
    : flow_(flow), groups_(std::move(groups)), uf_(static_cast<int>(groups_.area.size()))
  {
  }
  int find(int x) { return uf_.find(x); }
  double area(int x) { return groups_.area[uf_.find(x)]; }
  const FlowTriangle& ball(int x) { return flow_.triangles[groups_.ball[uf_.find(x)]]; }
  int count()
  {
    int c = 0;
    for (int i = 0; i < static_cast<int>(groups_.area.size()); ++i)
      c += uf_.find(i) == i;
    return c;
  }
  void unite(int a, int b)
  {
    a = uf_.find(a);
    b = uf_.find(b);
    if (a == b)
      return;
    if (groups_.area[a] < groups_.area[b])
      std::swap(a, b);
    uf_.parent[b] = a;
    groups_.area[a] += groups_.area[b];
    if (flow_.triangles[groups_.ball[b]].radius > flow_.triangles[groups_.ball[a]].radius)
      groups_.ball[a] = groups_.ball[b];
  }
  const Groups& groups() const { return groups_; }

private:
  const FlowDiscretization& flow_;
  Groups groups_;
  UnionFind uf_;
};

// The thesis's merge (algorithms.md 1.4): adjacent manifolds whose own maxima are close.
void mergeManifolds(const FlowDiscretization& flow, const Groups& raw,
                    const std::map<std::pair<int, int>, Chord>& chords, const SegmentationParams& params,
                    GroupMerger& merger)
{
  for (const auto& [key, c] : chords)
  {
    const FlowTriangle& ta = flow.triangles[raw.ball[c.a]];
    const FlowTriangle& tb = flow.triangles[raw.ball[c.b]];
    const bool merge = params.merge_rule == MergeRule::BallDistance ?
                           cv::norm(ta.center - tb.center) < params.merge_ratio * std::max(ta.radius, tb.radius) :
                           std::min(ta.radius, tb.radius) < params.persistence_ratio * c.height;
    if (merge)
      merger.unite(c.a, c.b);
  }
}

// Folds the smallest group into the neighbour across its longest chord; with only_small, only below the
// minimum area. Returns false when nothing was folded.
bool foldOnce(const std::map<std::pair<int, int>, Chord>& chords, double min_area, bool only_small,
              GroupMerger& merger)
{
  std::map<int, std::pair<double, int>> best_chord;  // group -> (length, neighbour group)
  for (const auto& [key, c] : chords)
  {
    const int a = merger.find(c.a), b = merger.find(c.b);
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
    if (victim < 0 || merger.area(g) < merger.area(victim))
      victim = g;
  if (victim < 0 || (only_small && merger.area(victim) >= min_area))
    return false;
  merger.unite(victim, best_chord[victim].second);
  return true;
}

// Moments, boxes and the ball of each segment from its triangles.
// A triangle's second moment along one axis is A/6 times this of its corners' coordinates: a^2 + b^2 + c^2 + ab + ac + bc.
double squareSum(double a, double b, double c)
{
  return a * a + b * b + c * c + a * b + a * c + b * c;
}

void measureSegments(const FlowDiscretization& flow, const std::vector<int>& tri_segment, Segmentation& seg)
{
  const size_t k = seg.segments.size();
  std::vector<cv::Point2f> box_min(k, cv::Point2f(1e30f, 1e30f)), box_max(k, cv::Point2f(-1e30f, -1e30f));
  std::vector<cv::Point2d> moment(k, cv::Point2d(0, 0)), moment2(k, cv::Point2d(0, 0));  // moment2: x^2, y^2
  for (size_t i = 0; i < flow.triangles.size(); ++i)
  {
    const int s = tri_segment[i];
    const FlowTriangle& t = flow.triangles[i];
    seg.segments[s].area += t.area;
    const cv::Point2f c = (t.p[0] + t.p[1] + t.p[2]) / 3.f;
    moment[s] += cv::Point2d(c.x, c.y) * t.area;
    moment2[s] += cv::Point2d(squareSum(t.p[0].x, t.p[1].x, t.p[2].x), squareSum(t.p[0].y, t.p[1].y, t.p[2].y)) *
                  (t.area / 6.0);
    for (const auto& p : t.p)
    {
      box_min[s] = cv::Point2f(std::min(box_min[s].x, p.x), std::min(box_min[s].y, p.y));
      box_max[s] = cv::Point2f(std::max(box_max[s].x, p.x), std::max(box_max[s].y, p.y));
    }
  }
  for (size_t s = 0; s < k; ++s)
  {
    Segment& out = seg.segments[s];
    out.centroid = out.area > 0 ? cv::Point2f(static_cast<float>(moment[s].x / out.area),
                                              static_cast<float>(moment[s].y / out.area))
                                : out.ball_center;
    out.box = cv::Rect2f(box_min[s], box_max[s]);
    if (out.area <= 0)
      continue;
    // A uniform w x h rectangle has sigma = w / sqrt(12): centroid +- sqrt(3) sigma gives it back exactly.
    const double sx = std::sqrt(std::max(0.0, moment2[s].x / out.area - double(out.centroid.x) * out.centroid.x));
    const double sy = std::sqrt(std::max(0.0, moment2[s].y / out.area - double(out.centroid.y) * out.centroid.y));
    const float hx = static_cast<float>(std::sqrt(3.0) * sx), hy = static_cast<float>(std::sqrt(3.0) * sy);
    out.core_box = cv::Rect2f(out.centroid.x - hx, out.centroid.y - hy, 2 * hx, 2 * hy) & out.box;
  }
}

// A segment's boundary edges (from, to) as std::multimap<int, int> held them: sorted by `from`, equal keys in the
// order they were added. Tracing takes the first edge left (the smallest key) and then, at each vertex, its first
// edge left: so the edges of one key go in order, and a cursor per key (the first edge not taken) answers both.
class EdgeLoops
{
public:
  explicit EdgeLoops(size_t vertices) : cursor_(vertices, -1) {}

  // The loops of `edges` (sorted as above); keeps the one of largest area (the first of equal ones).
  void trace(const std::vector<std::pair<int, int>>& edges, const std::vector<cv::Point2f>& samples,
             std::vector<cv::Point2f>& outline)
  {
    const int n = static_cast<int>(edges.size());
    for (int e = n - 1; e >= 0; --e)
      cursor_[static_cast<size_t>(edges[static_cast<size_t>(e)].first)] = e;
    double best_area = -1.0;
    for (int first = 0, left = n; left > 0;)
    {
      while (first < cursor_[static_cast<size_t>(edges[static_cast<size_t>(first)].first)])
        ++first;  // taken
      std::vector<cv::Point2f> loop;
      loop.reserve(static_cast<size_t>(left));
      const int start = edges[static_cast<size_t>(first)].first;
      int cur = start, e = first;
      while (e >= 0)
      {
        loop.push_back(samples[static_cast<size_t>(cur)]);
        ++cursor_[static_cast<size_t>(cur)];
        --left;
        cur = edges[static_cast<size_t>(e)].second;
        if (cur == start)
          break;
        e = next(edges, cur);
      }
      const double a = loop.size() >= 3 ? std::abs(cv::contourArea(loop)) : 0.0;
      if (a > best_area)
      {
        best_area = a;
        outline = std::move(loop);
      }
    }
    for (const auto& edge : edges)
      cursor_[static_cast<size_t>(edge.first)] = -1;
  }

private:
  // The first edge left from vertex v, -1 if none.
  int next(const std::vector<std::pair<int, int>>& edges, int v) const
  {
    const int c = cursor_[static_cast<size_t>(v)];
    return c >= 0 && c < static_cast<int>(edges.size()) && edges[static_cast<size_t>(c)].first == v ? c : -1;
  }
  std::vector<int> cursor_;  // per vertex: its first edge not taken; -1: none in this segment
};

// Outline (the largest loop of each segment's boundary edges), its boundary samples and the links between
// segments (the longest chord of each adjacent pair).
void traceSegments(const FlowDiscretization& flow, const std::vector<int>& tri_segment, Segmentation& seg)
{
  const size_t k = seg.segments.size();
  std::vector<std::vector<std::pair<int, int>>> next(k);
  std::vector<std::vector<char>> has_sample(k);
  std::map<std::pair<int, int>, SegmentLink> links;
  for (size_t i = 0; i < flow.triangles.size(); ++i)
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
      next[s].emplace_back(a, b);
      if (j >= 0)
      {
        const cv::Point2f p = t.p[(e + 1) % 3], q = t.p[(e + 2) % 3];
        const float len = static_cast<float>(cv::norm(p - q));
        SegmentLink& l = links[std::minmax(s, tri_segment[j])];
        if (len > l.length)
          l = SegmentLink{std::min(s, tri_segment[j]), std::max(s, tri_segment[j]), p, q, len};
        continue;
      }
      auto& hs = has_sample[s];
      if (hs.empty())
        hs.assign(flow.samples.size(), 0);
      hs[a] = hs[b] = 1;
    }
  }
  for (const auto& [key, l] : links)
    seg.links.push_back(l);
  EdgeLoops loops(flow.samples.size());
  for (size_t s = 0; s < k; ++s)
  {
    Segment& out = seg.segments[s];
    std::stable_sort(next[s].begin(), next[s].end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    loops.trace(next[s], flow.samples, out.outline);
    if (!has_sample[s].empty())
      for (size_t v = 0; v < flow.samples.size(); ++v)
        if (has_sample[s][v])
          out.samples.push_back(flow.samples[v]);
  }
}

// The merged groups as output segments, sorted by area (largest first); links renumbered to that order.
Segmentation buildSegments(const FlowDiscretization& flow, GroupMerger& merger)
{
  Segmentation seg;
  const Groups& g = merger.groups();
  std::vector<int> out_index(g.area.size(), -1);  // per root group: its segment
  for (int i = 0; i < static_cast<int>(g.area.size()); ++i)
    if (merger.find(i) == i)
    {
      out_index[static_cast<size_t>(i)] = static_cast<int>(seg.segments.size());
      Segment s;
      const FlowTriangle& max_t = merger.ball(i);
      s.ball_center = max_t.center;
      s.ball_radius = static_cast<float>(max_t.radius);
      seg.segments.push_back(s);
    }
  std::vector<int> tri_segment(flow.triangles.size());
  for (size_t i = 0; i < flow.triangles.size(); ++i)
    tri_segment[i] = out_index[static_cast<size_t>(merger.find(g.of_triangle[i]))];
  measureSegments(flow, tri_segment, seg);
  traceSegments(flow, tri_segment, seg);
  std::vector<int> order(seg.segments.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&seg](int a, int b) { return seg.segments[a].area > seg.segments[b].area; });
  std::vector<int> rank(order.size());
  std::vector<Segment> sorted;
  sorted.reserve(order.size());
  for (size_t r = 0; r < order.size(); ++r)
  {
    rank[order[r]] = static_cast<int>(r);
    sorted.push_back(std::move(seg.segments[order[r]]));
  }
  seg.segments = std::move(sorted);
  for (auto& l : seg.links)
  {
    l.a = rank[l.a];
    l.b = rank[l.b];
    if (l.a > l.b)
      std::swap(l.a, l.b);
  }
  return seg;
}

}  // namespace

// Second moments of the triangles whose circumradius is at least kThickRadius of the largest. Limbs are thinner
// than that and leave it out; so does a head.
BodyAxis thickPartAxis(const FlowDiscretization& flow)
{
  constexpr double kThickRadius = 0.55;  // training seeds 1-3: 0.5-0.6 alike, 0.75 too few triangles
  BodyAxis out;
  double r_max = 0.0;
  for (const auto& t : flow.triangles)
    if (std::isfinite(t.radius))
      r_max = std::max(r_max, t.radius);
  double a = 0.0, mx = 0.0, my = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (const auto& t : flow.triangles)
  {
    if (!(t.radius >= kThickRadius * r_max) || !(t.area > 0.0))
      continue;
    // Mixed second moment of a triangle about the origin: A/12 (2 sum x_i y_i + sum_{i!=j} x_i y_j).
    const cv::Point2d p0(t.p[0]), p1(t.p[1]), p2(t.p[2]);
    a += t.area;
    mx += t.area * (p0.x + p1.x + p2.x) / 3.0;
    my += t.area * (p0.y + p1.y + p2.y) / 3.0;
    sxx += t.area / 6.0 * squareSum(p0.x, p1.x, p2.x);
    syy += t.area / 6.0 * squareSum(p0.y, p1.y, p2.y);
    sxy += t.area / 12.0 * (2.0 * (p0.x * p0.y + p1.x * p1.y + p2.x * p2.y) + p0.x * p1.y + p1.x * p0.y +
                            p0.x * p2.y + p2.x * p0.y + p1.x * p2.y + p2.x * p1.y);
  }
  if (!(a > 0.0))
    return out;
  mx /= a;
  my /= a;
  const double cxx = sxx / a - mx * mx, cyy = syy / a - my * my, cxy = sxy / a - mx * my;
  const double mean = 0.5 * (cxx + cyy), d = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  const double major = mean + d, minor = mean - d;
  if (!(major > 0.0) || !std::isfinite(major))
    return out;
  // Eigenvector of the major eigenvalue, turned to point up.
  cv::Point2d v = std::abs(cxy) > 1e-12 ? cv::Point2d(cxy, major - cxx) : (cxx >= cyy ? cv::Point2d(1, 0) : cv::Point2d(0, 1));
  v *= 1.0 / std::hypot(v.x, v.y);
  if (v.y > 0.0 || (v.y == 0.0 && v.x < 0.0))
    v = -v;
  out.axis = cv::Point2f(static_cast<float>(v.x), static_cast<float>(v.y));
  out.elongation = static_cast<float>(minor > 1e-12 ? std::min(major / minor, 1e6) : 1e6);
  return out;
}

Segmentation segmentFlow(const FlowDiscretization& flow, const SegmentationParams& params)
{
  if (flow.triangles.empty())
  {
    Segmentation seg;
    seg.missing_delaunay_edges = flow.missing_edges;
    return seg;
  }
  const bool narrowing = params.merge_rule == MergeRule::Narrowing;
  const Groups raw = narrowing ? Groups() : rawManifolds(flow);  // the narrowing rule reads only their number
  const int raw_count = narrowing ? manifoldCount(flow) : static_cast<int>(raw.area.size());
  Groups start = narrowing ? groupsOf(flow, narrowingRegions(flow, params.narrowing)) : raw;
  const std::map<std::pair<int, int>, Chord> chords = separatingChords(flow, start.of_triangle);
  const double total_area = std::accumulate(start.area.begin(), start.area.end(), 0.0);
  GroupMerger merger(flow, std::move(start));
  if (!narrowing)
    mergeManifolds(flow, raw, chords, params, merger);
  // Fold: first everything under the minimum area, then the smallest until k remain.
  while (foldOnce(chords, params.min_area_fraction * total_area, true, merger))
  {
  }
  const int k = std::max(params.num_segments, 1);
  while (merger.count() > k && foldOnce(chords, 0.0, false, merger))
  {
  }
  Segmentation seg = buildSegments(flow, merger);
  seg.missing_delaunay_edges = flow.missing_edges;
  seg.raw_segments = raw_count;
  seg.figure_area = total_area;
  const BodyAxis axis = thickPartAxis(flow);
  seg.body_axis = axis.axis;
  seg.body_elongation = axis.elongation;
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
