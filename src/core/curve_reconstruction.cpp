#include <torso_tracker/curve_reconstruction.hpp>

#include "cgal_types.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <map>
#include <set>

namespace torso_tracker
{
namespace
{
using cgal::Delaunay;

// Inserts finite, distinct points; `handles[i]` is the vertex of point i (duplicates share one).
void triangulate(const std::vector<cv::Point2f>& points, Delaunay& dt, std::vector<Delaunay::Vertex_handle>& handles)
{
  std::vector<std::pair<cgal::Point, int>> input;
  input.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    if (cgal::finitePoint(points[i].x, points[i].y))
      input.emplace_back(cgal::Point(points[i].x, points[i].y), static_cast<int>(i));
  dt.insert(input.begin(), input.end());
  handles.assign(points.size(), Delaunay::Vertex_handle());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    handles[v->info()] = v;
  // Duplicates were merged: map them to the surviving vertex by position.
  std::map<std::pair<float, float>, Delaunay::Vertex_handle> by_pos;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    by_pos[{static_cast<float>(v->point().x()), static_cast<float>(v->point().y())}] = v;
  for (size_t i = 0; i < points.size(); ++i)
    if (handles[i] == Delaunay::Vertex_handle() && cgal::finitePoint(points[i].x, points[i].y))
    {
      auto it = by_pos.find({points[i].x, points[i].y});
      if (it != by_pos.end())
        handles[i] = it->second;
    }
}
double dist2(const cv::Point2f& a, const cv::Point2f& b)
{
  const cv::Point2f d = a - b;
  return d.dot(d);
}

void removeEdge(std::map<int, std::vector<int>>& adj, int a, int b)
{
  auto& na = adj[a];
  na.erase(std::remove(na.begin(), na.end(), b), na.end());
  auto& nb = adj[b];
  nb.erase(std::remove(nb.begin(), nb.end(), a), nb.end());
}

// Where the sample is locally too sparse or noisy, NN-crust leaves a vertex of degree 3. Drop the longest
// surplus edges (preferring ones between two such vertices), then close the gaps this opens by joining
// mutually nearest open ends.
void pruneBranches(const std::vector<cv::Point2f>& pts, std::map<int, std::vector<int>>& adj)
{
  for (int pass = 0; pass < 2; ++pass)
    for (auto& [v, nb] : adj)
      while (nb.size() > 2)
      {
        int worst = -1;
        double worst_len = -1.0;
        for (int w : nb)
        {
          if (pass == 0 && adj[w].size() <= 2)
            continue;
          const double l = dist2(pts[v], pts[w]);
          if (l > worst_len)
          {
            worst_len = l;
            worst = w;
          }
        }
        if (worst < 0)
          break;
        removeEdge(adj, v, worst);
      }
  std::vector<int> ends;
  for (const auto& [v, nb] : adj)
    if (nb.size() == 1)
      ends.push_back(v);
  for (int a : ends)
  {
    if (adj[a].size() != 1)
      continue;
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int b : ends)
      if (b != a && adj[b].size() == 1 && adj[a][0] != b && dist2(pts[a], pts[b]) < best_d)
      {
        best_d = dist2(pts[a], pts[b]);
        best = b;
      }
    if (best < 0)
      continue;
    // Mutual nearest open ends only, so distinct curves are not bridged.
    int back = -1;
    double back_d = std::numeric_limits<double>::infinity();
    for (int c : ends)
      if (c != best && adj[c].size() == 1 && adj[best][0] != c && dist2(pts[best], pts[c]) < back_d)
      {
        back_d = dist2(pts[best], pts[c]);
        back = c;
      }
    if (back == a)
    {
      adj[a].push_back(best);
      adj[best].push_back(a);
    }
  }
}
}  // namespace

std::vector<std::pair<int, int>> nnCrustEdges(const std::vector<cv::Point2f>& points)
{
  Delaunay dt;
  std::vector<Delaunay::Vertex_handle> handles;
  triangulate(points, dt, handles);
  std::set<std::pair<int, int>> edges;
  if (dt.dimension() < 1)
    return {};
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
  {
    const cgal::Point p = v->point();
    // Nearest neighbour: the shortest incident Delaunay edge (NN is always a Delaunay edge).
    Delaunay::Vertex_handle nn;
    double best = std::numeric_limits<double>::infinity();
    std::vector<Delaunay::Vertex_handle> adjacent;
    auto circ = dt.incident_vertices(v), done = circ;
    do
    {
      if (!dt.is_infinite(circ))
      {
        adjacent.push_back(circ);
        const double d = CGAL::squared_distance(p, circ->point());
        if (d < best)
        {
          best = d;
          nn = circ;
        }
      }
    } while (++circ != done);
    if (nn == Delaunay::Vertex_handle())
      continue;
    edges.insert(std::minmax(v->info(), nn->info()));
    // Half neighbour: the shortest edge making an angle > 90 degrees with the nearest-neighbour edge.
    const cgal::K::Vector_2 to_nn = nn->point() - p;
    Delaunay::Vertex_handle half;
    double best_half = std::numeric_limits<double>::infinity();
    for (const auto& w : adjacent)
    {
      if (w == nn || to_nn * (w->point() - p) >= 0.0)
        continue;
      const double d = CGAL::squared_distance(p, w->point());
      if (d < best_half)
      {
        best_half = d;
        half = w;
      }
    }
    if (half != Delaunay::Vertex_handle())
      edges.insert(std::minmax(v->info(), half->info()));
  }
  return {edges.begin(), edges.end()};
}

std::vector<std::vector<cv::Point2f>> reconstructCurves(const std::vector<cv::Point2f>& points)
{
  const auto edges = nnCrustEdges(points);
  std::map<int, std::vector<int>> adj;
  for (const auto& e : edges)
  {
    adj[e.first].push_back(e.second);
    adj[e.second].push_back(e.first);
  }
  pruneBranches(points, adj);
  std::vector<std::vector<cv::Point2f>> curves;
  std::set<int> seen;
  for (const auto& [start, nbrs] : adj)
  {
    if (seen.count(start))
      continue;
    // Collect the component and check that it is a simple cycle (every degree 2).
    std::vector<int> component{start};
    seen.insert(start);
    bool simple = true;
    for (size_t k = 0; k < component.size(); ++k)
    {
      const auto& nb = adj[component[k]];
      if (nb.size() != 2)
        simple = false;
      for (int w : nb)
        if (seen.insert(w).second)
          component.push_back(w);
    }
    if (!simple || component.size() < 3)
      continue;
    std::vector<cv::Point2f> loop;
    int prev = -1, cur = start;
    do
    {
      loop.push_back(points[cur]);
      const auto& nb = adj[cur];
      const int next = nb[0] != prev ? nb[0] : nb[1];
      prev = cur;
      cur = next;
    } while (cur != start && loop.size() <= component.size());
    // A loop with no area (a closed-up open chain, e.g. a line) encloses nothing.
    if (loop.size() == component.size() &&
        std::abs(cv::contourArea(loop)) > 1e-3 * std::pow(cv::arcLength(loop, true), 2))
      curves.push_back(std::move(loop));
  }
  return curves;
}

int countNonDelaunayEdges(const std::vector<cv::Point2f>& loop)
{
  const int n = static_cast<int>(loop.size());
  if (n < 3)
    return 0;
  Delaunay dt;
  std::vector<Delaunay::Vertex_handle> handles;
  triangulate(loop, dt, handles);
  int missing = 0;
  for (int i = 0; i < n; ++i)
  {
    const auto a = handles[i], b = handles[(i + 1) % n];
    if (a == Delaunay::Vertex_handle() || b == Delaunay::Vertex_handle() || a == b)
      continue;
    if (!dt.is_edge(a, b))
      ++missing;
  }
  return missing;
}

}  // namespace torso_tracker
