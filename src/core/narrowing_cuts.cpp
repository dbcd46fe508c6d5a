// Segments that follow a body's parts (not the thesis: see flow_segmentation.hpp, MergeRule::Narrowing).
// The inside triangles of a simple contour form a tree (each inside edge, a chord, splits the figure in two).
// A chord is cut when the smaller side is a limb (a sizeable part, narrower than the torso's thickest ball
// and longer than the chord) and the chord is a narrowing (the body behind it is much wider: armpit, neck,
// hip) or a branching (it leaves a junction triangle beside another limb: the crotch of two legs in profile,
// where the legs are as wide as the pelvis). The flow's stable manifolds do not give these cuts: along a
// limb that widens towards the torso the flow runs into the torso's maximum.
#include <torso_tracker/flow_segmentation.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace torso_tracker
{
namespace
{
struct Tree
{
  std::vector<int> parent;  ///< -1 for the root (and for triangles it does not reach)
  std::vector<int> order;   ///< breadth-first from the root
  std::vector<double> sub;  ///< area of each triangle's subtree
  std::vector<double> down; ///< longest path from a triangle's centroid into its subtree [px]
  std::vector<double> up;   ///< longest path from a triangle's centroid leaving through its parent [px]
  std::vector<cv::Point2d> moment;  ///< area moment (sum of area * centroid) of each triangle's subtree
};

cv::Point2f centroid(const FlowTriangle& t)
{
  return (t.p[0] + t.p[1] + t.p[2]) / 3.f;
}

std::vector<cv::Point2f> centroidsOf(const FlowDiscretization& f)
{
  std::vector<cv::Point2f> g;
  g.reserve(f.triangles.size());
  for (const FlowTriangle& t : f.triangles)
    g.push_back(centroid(t));
  return g;
}

// The distance between the centroids g of triangles a and b.
double hop(const std::vector<cv::Point2f>& g, int a, int b)
{
  return cv::norm(g[a] - g[b]);
}

// The root is the thickest maximum (the torso's ball in every pose the evaluation has).
int thickestMaximum(const FlowDiscretization& f)
{
  int best = 0;
  for (int i = 0; i < static_cast<int>(f.triangles.size()); ++i)
  {
    const FlowTriangle& t = f.triangles[i];
    const FlowTriangle& b = f.triangles[best];
    const bool t_max = t.successor < 0, b_max = b.successor < 0;
    if ((t_max && !b_max) || (t_max == b_max && t.radius > b.radius))
      best = i;
  }
  return best;
}

// Breadth-first spanning tree, subtree areas and the longest paths down and up (rerooting); g: the centroids.
Tree spanningTree(const FlowDiscretization& f, int root, const std::vector<cv::Point2f>& g)
{
  const int n = static_cast<int>(f.triangles.size());
  Tree t{std::vector<int>(n, -1), {}, std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
         std::vector<double>(n, 0.0), std::vector<cv::Point2d>(n, cv::Point2d(0, 0))};
  std::vector<char> seen(n, 0);
  t.order.push_back(root);
  seen[root] = 1;
  for (size_t k = 0; k < t.order.size(); ++k)
    for (int j : f.triangles[t.order[k]].neighbor)
      if (j >= 0 && !seen[j])
      {
        seen[j] = 1;
        t.parent[j] = t.order[k];
        t.order.push_back(j);
      }
  std::vector<double> best1(n, 0.0), best2(n, 0.0);  // two longest child paths of each triangle
  std::vector<int> best_child(n, -1);
  for (auto it = t.order.rbegin(); it != t.order.rend(); ++it)
  {
    const int c = *it;
    t.sub[c] += f.triangles[c].area;
    t.moment[c] += cv::Point2d(g[c].x, g[c].y) * f.triangles[c].area;
    t.down[c] = best1[c];
    const int u = t.parent[c];
    if (u < 0)
      continue;
    t.sub[u] += t.sub[c];
    t.moment[u] += t.moment[c];
    const double len = hop(g, u, c) + t.down[c];
    if (len > best1[u])
    {
      best2[u] = best1[u];
      best1[u] = len;
      best_child[u] = c;
    }
    else
      best2[u] = std::max(best2[u], len);
  }
  for (int c : t.order)
  {
    const int u = t.parent[c];
    if (u >= 0)
      t.up[c] = hop(g, u, c) + std::max(t.up[u], best_child[u] == c ? best2[u] : best1[u]);
  }
  return t;
}

// Quick exact answers for Cutter::reaches, per subtree: the centroids farthest along eight directions (on the
// side's hull, so usually one is far enough from a chord: yes), the box of its centroids (its farthest corner
// too near: no) and its preorder range (which triangles the rest of the tree holds). A side's search reads any of
// its triangles in any order, so these answer as it does; when they cannot, it runs.
struct SideIndex
{
  static constexpr int kDirs = 8;
  std::vector<std::array<int, kDirs>> extreme;
  std::vector<std::array<float, 4>> box;  ///< x0, y0, x1, y1
  std::vector<int> first, last;           ///< preorder range of the subtree

  SideIndex(const Tree& t, const std::vector<cv::Point2f>& g)
    : extreme(g.size()), box(g.size()), first(g.size(), 0), last(g.size(), 0)
  {
    static const float dir[kDirs][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
    std::vector<int> size(g.size(), 1), next(g.size(), 0);
    std::vector<std::array<float, kDirs>> along(g.size());  // each centroid's projection on each direction
    for (int c : t.order)
    {
      extreme[c].fill(c);
      box[c] = {g[c].x, g[c].y, g[c].x, g[c].y};
      for (int d = 0; d < kDirs; ++d)
        along[c][d] = dir[d][0] * g[c].x + dir[d][1] * g[c].y;
    }
    for (auto it = t.order.rbegin(); it != t.order.rend(); ++it)
    {
      const int c = *it, u = t.parent[c];
      if (u < 0)
        continue;
      size[u] += size[c];
      for (int d = 0; d < kDirs; ++d)
        if (along[extreme[c][d]][d] > along[extreme[u][d]][d])
          extreme[u][d] = extreme[c][d];
      box[u] = {std::min(box[u][0], box[c][0]), std::min(box[u][1], box[c][1]), std::max(box[u][2], box[c][2]),
                std::max(box[u][3], box[c][3])};
    }
    for (int c : t.order)  // breadth-first: a parent's range is set before its children's
    {
      const int u = t.parent[c];
      first[c] = u < 0 ? 0 : next[u];
      if (u >= 0)
        next[u] += size[c];
      next[c] = first[c] + 1;
      last[c] = first[c] + size[c] - 1;
    }
  }
  bool inSubtree(int t, int c) const { return first[c] <= first[t] && first[t] <= last[c]; }
};

class Cutter
{
public:
  Cutter(const FlowDiscretization& f, const NarrowingParams& p)
    : f_(f), p_(p), centroid_(centroidsOf(f)), tree_(spanningTree(f, thickestMaximum(f), centroid_)),
      total_(tree_.sub[tree_.order.front()]), max_width_(2.0 * p.limb_width * f.triangles[tree_.order.front()].radius),
      index_(tree_, centroid_)
  {
    // Every tree chord's length and midpoint (from its parent triangle, as length() and midpoint() give them) and
    // every triangle's count of inside neighbours, read by the searches again and again: computed once.
    const int n = static_cast<int>(f.triangles.size());
    chord_length_.assign(static_cast<size_t>(n), 0.0);
    chord_mid_.assign(static_cast<size_t>(n), cv::Point2f());
    degree_.resize(static_cast<size_t>(n));
    for (int c = 0; c < n; ++c)
    {
      const int u = tree_.parent[c];
      if (u >= 0)
      {
        chord_length_[c] = length(u, c);
        chord_mid_[c] = midpoint(u, c);
      }
      degree_[c] = static_cast<int>(std::count_if(f.triangles[c].neighbor.begin(), f.triangles[c].neighbor.end(),
                                                  [](int j) { return j >= 0; }));
    }
    // Per triangle: which of its neighbour slots are tree edges (bit e), and a sleeve triangle's two neighbours.
    tree_edge_.assign(static_cast<size_t>(n), 0);
    sleeve_.assign(static_cast<size_t>(n), {-1, -1});
    for (int c = 0; c < n; ++c)
    {
      int k = 0;
      for (int e = 0; e < 3; ++e)
      {
        const int j = f.triangles[c].neighbor[e];
        if (j < 0)
          continue;
        if (tree_.parent[j] == c || tree_.parent[c] == j)
          tree_edge_[c] = static_cast<uint8_t>(tree_edge_[c] | 1 << e);
        if (k < 2)
          sleeve_[c][k] = j;
        ++k;
      }
    }
    // A triangle's median edge, read by widestBehind for every chord near it: computed once.
    median_edge_.reserve(f.triangles.size());
    for (const FlowTriangle& tr : f.triangles)
    {
      // The middle of the three (what sorting them puts in the middle; lengths of finite points are no NaN).
      const double a = cv::norm(tr.p[1] - tr.p[2]), b = cv::norm(tr.p[2] - tr.p[0]), c = cv::norm(tr.p[0] - tr.p[1]);
      median_edge_.push_back(std::max(std::min(a, b), std::min(std::max(a, b), c)));
    }
    const BodyAxis a = thickPartAxis(f);
    up_ = a.elongation >= kAxisElongation ? a.axis : cv::Point2f(0.f, -1.f);
  }

  std::vector<int> regions()
  {
    std::vector<Candidate> cands;
    for (int c : tree_.order)
      if (tree_.parent[c] >= 0)
        consider(tree_.parent[c], c, cands);
    std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    const int n = static_cast<int>(f_.triangles.size());
    cut_.assign(n, 0);
    suppressed_.assign(n, 0);
    for (const Candidate& c : cands)
      if (!suppressed_[c.child])
        accept(c);
    if (p_.hip_height > 0.0)
      hipCut();
    keepPelvis();
    return label();
  }

private:
  struct Candidate
  {
    int parent, child;  // the chord is the edge between them, keyed by the child
    double score;
    int limb_side;      // parent or child: the side that is the limb
  };
  static constexpr float kAxisElongation = 1.5f;  // below: the thick part has no direction; the image's up
  const FlowDiscretization& f_;
  const NarrowingParams& p_;
  std::vector<cv::Point2f> centroid_;   // per triangle, read by every search from a chord: computed once
  Tree tree_;
  double total_, max_width_;
  cv::Point2f up_;
  int hip_cut_ = -1;
  std::vector<char> cut_, suppressed_;  // per child triangle: its parent edge is cut / may not be cut
  std::vector<double> median_edge_;     // per triangle
  std::vector<double> chord_length_;    // per child triangle: length(parent, child)
  std::vector<cv::Point2f> chord_mid_;  // per child triangle: midpoint(parent, child)
  std::vector<int> degree_;             // per triangle: its inside neighbours
  std::vector<uint8_t> tree_edge_;      // per triangle: bit e set when neighbor[e] is its parent or a child
  std::vector<std::array<int, 2>> sleeve_;  // per triangle: its first two inside neighbours (a sleeve's both)
  SideIndex index_;
  mutable std::vector<std::pair<int, int>> stack_;  // (triangle, where from) of reaches and widestBehind

  int edgeIndex(int a, int b) const
  {
    for (int e = 0; e < 3; ++e)
      if (f_.triangles[a].neighbor[e] == b)
        return e;
    return -1;
  }
  cv::Point2f midpoint(int a, int b) const
  {
    const FlowTriangle& t = f_.triangles[a];
    const int e = edgeIndex(a, b);
    return (t.p[(e + 1) % 3] + t.p[(e + 2) % 3]) * 0.5f;
  }
  double length(int a, int b) const
  {
    const FlowTriangle& t = f_.triangles[a];
    const int e = edgeIndex(a, b);
    return cv::norm(t.p[(e + 1) % 3] - t.p[(e + 2) % 3]);
  }
  // length() and midpoint() of the chord between u and c, from the cache when it is the tree edge c -> u.
  double chordLength(int u, int c) const { return tree_.parent[c] == u ? chord_length_[c] : length(u, c); }
  cv::Point2f chordMid(int u, int c) const { return tree_.parent[c] == u ? chord_mid_[c] : midpoint(u, c); }
  // The other inside neighbour of a sleeve triangle (two inside neighbours), coming from `prev`.
  int nextInSleeve(int cur, int prev) const
  {
    if (degree_[static_cast<size_t>(cur)] == 2)  // the last inside neighbour that is not prev, as the loop below
    {
      const std::array<int, 2>& two = sleeve_[static_cast<size_t>(cur)];
      return two[1] != prev ? two[1] : two[0];
    }
    int nxt = -1;
    for (int j : f_.triangles[cur].neighbor)
      if (j >= 0 && j != prev)
        nxt = j;
    return nxt;
  }
  int degree(int t) const { return degree_[static_cast<size_t>(t)]; }

  // Does a triangle centroid of the side of edge (u, c) that holds `side` lie at least `target` from the
  // chord's midpoint? Stops at the first one (only the comparison is used, not the farthest distance).
  bool reaches(int u, int c, int side, double target) const
  {
    const cv::Point2f m = chordMid(u, c);
    const int known = quickReach(c, side == c, m, target);
    if (known >= 0)
      return known == 1;
    stack_.assign(1, {side, side == c ? u : c});
    while (!stack_.empty())
    {
      const auto [t, prev] = stack_.back();
      stack_.pop_back();
      if (static_cast<double>(cv::norm(centroid_[t] - m)) >= target)
        return true;
      for (int e = 0; e < 3; ++e)
      {
        const int j = f_.triangles[t].neighbor[e];
        if ((tree_edge_[static_cast<size_t>(t)] >> e & 1) && j != prev)
          stack_.emplace_back(j, t);
      }
    }
    return false;
  }

  // reaches' answer from index_ (1 yes, 0 no) or -1: from the subtree of c (inside) or the rest of the tree.
  // The box's corner is compared with a margin: the search's distances round the centroids' float offsets.
  int quickReach(int c, bool inside, const cv::Point2f& m, double target) const
  {
    const int from = inside ? c : tree_.order.front();
    const std::array<float, 4>& b = index_.box[static_cast<size_t>(from)];
    const double dx = std::max(std::abs(static_cast<double>(b[0]) - m.x), std::abs(static_cast<double>(b[2]) - m.x));
    const double dy = std::max(std::abs(static_cast<double>(b[1]) - m.y), std::abs(static_cast<double>(b[3]) - m.y));
    if (std::sqrt(dx * dx + dy * dy) * (1.0 + 1e-6) < target)
      return 0;
    for (const int t : index_.extreme[static_cast<size_t>(from)])
      if ((inside || !index_.inSubtree(t, c)) && static_cast<double>(cv::norm(centroid_[t] - m)) >= target)
        return 1;
    return -1;
  }

  // Is the side of tree edge (u, c) that holds `side` (u or c) a limb? Without the width test: a sizeable,
  // elongated part (a branch at a junction, whose chord there runs diagonally).
  bool limb(int u, int c, int side, bool width_test = true) const
  {
    const double area = side == c ? tree_.sub[c] : total_ - tree_.sub[c];
    const double len = chordLength(u, c);
    if (area < p_.min_part_fraction * total_ || area > p_.max_part_fraction * total_ ||
        (width_test && len > max_width_))
      return false;
    // Cheap bound first: the longest centroid path is at least the straight distance.
    const double m = cv::norm(chordMid(u, c) - centroid_[side]);
    const double hop_uc = cv::norm(centroid_[u] - centroid_[c]);  // hop(f_, u, c)
    const double path = m + (side == c ? tree_.down[c] : tree_.up[c] - hop_uc);
    return path >= p_.elongation * len && reaches(u, c, side, p_.elongation * len);
  }

  // The body's width behind a chord: the largest median edge of the triangles whose centroids lie within
  // `behind` chord lengths of its midpoint m on the side of `start` (not crossing back to `from`). A sleeve
  // triangle's median edge spans its tube; a diagonal is never a median.
  double widestBehind(int start, int from, const cv::Point2f& m, double len) const
  {
    double widest = 0.0;
    const double radius = std::max(1.0, p_.behind * len);
    stack_.assign(1, {start, from});
    while (!stack_.empty())
    {
      const auto [t, prev] = stack_.back();
      stack_.pop_back();
      widest = std::max(widest, median_edge_[static_cast<size_t>(t)]);
      for (int e = 0; e < 3; ++e)
      {
        const int j = f_.triangles[t].neighbor[e];
        if ((tree_edge_[static_cast<size_t>(t)] >> e & 1) && j != prev && j != from && cv::norm(centroid_[j] - m) <= radius)
          stack_.emplace_back(j, t);
      }
    }
    return widest;
  }

  // Another limb leaves the first junction triangle (three inside neighbours) found behind the chord (sleeve
  // triangles within twice `behind` chord lengths of its midpoint m), from `start`, not going back to `from`.
  bool siblingLimb(int start, int from, const cv::Point2f& m, double len) const
  {
    int prev = from, cur = start;
    while (degree(cur) == 2 && cv::norm(centroid_[cur] - m) <= 2.0 * p_.behind * len)
    {
      const int nxt = nextInSleeve(cur, prev);
      prev = cur;
      cur = nxt;
    }
    if (degree(cur) != 3)
      return false;
    for (int j : f_.triangles[cur].neighbor)
    {
      if (j == prev)
        continue;
      const bool j_is_child = tree_.parent[j] == cur;
      if (!j_is_child && tree_.parent[cur] != j)
        continue;  // not a tree edge
      if (limb(j_is_child ? cur : j, j_is_child ? j : cur, j, false))
        return true;
    }
    return false;
  }

  void consider(int u, int c, std::vector<Candidate>& out) const
  {
    for (const int side : {c, u})
    {
      if (!limb(u, c, side))
        continue;
      const int behind = side == c ? u : c;
      const double len = chordLength(u, c);
      const double widest = widestBehind(behind, side, chordMid(u, c), len);
      const double score = widest / std::max(len, 1e-6);
      const bool narrowing = len <= p_.neck_ratio * widest;
      const bool branching = !narrowing && siblingLimb(behind, side, chordMid(u, c), len);
      if (narrowing || branching)
        out.push_back(Candidate{u, c, narrowing ? score : 1.0 / p_.neck_ratio, side});
    }
  }

  // The limb's direction: from the chord's midpoint to the centroid of the limb side.
  cv::Point2f limbAxis(const Candidate& c) const
  {
    const double area = c.limb_side == c.child ? tree_.sub[c.child] : total_ - tree_.sub[c.child];
    const cv::Point2d m =
        c.limb_side == c.child ? tree_.moment[c.child] : tree_.moment[tree_.order.front()] - tree_.moment[c.child];
    const cv::Point2f d = cv::Point2f(static_cast<float>(m.x / area), static_cast<float>(m.y / area)) -
                          chordMid(c.parent, c.child);
    const float n = static_cast<float>(cv::norm(d));
    return n > 0.f ? d / n : cv::Point2f(0.f, 1.f);
  }

  // A chord at a junction or an armpit runs diagonally; the part's border is the limb's cross-section. Among
  // the chords of the sleeve triangles within one chord length into the limb, take the one most perpendicular
  // to the limb's direction.
  Candidate straightened(const Candidate& c) const
  {
    const cv::Point2f axis = limbAxis(c);
    auto across = [&](int a, int b) {
      const FlowTriangle& t = f_.triangles[a];
      const int e = edgeIndex(a, b);
      const cv::Point2f d = t.p[(e + 1) % 3] - t.p[(e + 2) % 3];
      const float n = static_cast<float>(cv::norm(d));
      return n > 0.f ? std::abs(d.cross(axis)) / n : 0.f;
    };
    Candidate best = c;
    float best_across = across(c.parent, c.child);
    const cv::Point2f m = chordMid(c.parent, c.child);
    const double reach = chordLength(c.parent, c.child);
    int prev = c.limb_side == c.child ? c.parent : c.child, cur = c.limb_side;
    while (degree(cur) == 2)
    {
      const int nxt = nextInSleeve(cur, prev);
      if (cv::norm(midpoint(cur, nxt) - m) > reach)
        break;
      const float a = across(cur, nxt);
      if (a > best_across + 0.02f)
      {
        best_across = a;
        const bool nxt_is_child = tree_.parent[nxt] == cur;
        best = Candidate{nxt_is_child ? cur : nxt, nxt_is_child ? nxt : cur, c.score, nxt};
      }
      prev = cur;
      cur = nxt;
    }
    return best;
  }

  // Cuts the chord and suppresses the parallel chords of the same tube (sleeve triangles within 1.5 chords).
  void accept(const Candidate& original)
  {
    const Candidate c = straightened(original);
    suppressed_[original.child] = 1;
    cut_[c.child] = 1;
    const cv::Point2f m = chordMid(c.parent, c.child);
    const double reach = 1.5 * chordLength(c.parent, c.child);
    for (const int start : {c.parent, c.child})
    {
      int prev = start == c.parent ? c.child : c.parent, cur = start;
      while (degree(cur) == 2 && cv::norm(centroid_[cur] - m) <= reach)
      {
        const int nxt = nextInSleeve(cur, prev);
        const int child = tree_.parent[nxt] == cur ? nxt : cur;
        suppressed_[child] = 1;
        prev = cur;
        cur = nxt;
      }
    }
  }

  // Legs side by side in profile, or crossing in a stride, are one column as wide as the pelvis: no
  // narrowing, no branching. When the torso's region reaches the shins, it is cut at the chord of its path
  // down that is nearest the crotch's height (hip_height of the figure's height above its lowest point).
  void hipCut()
  {
    const std::vector<int> region = label();
    const int root = tree_.order.front();
    float top = 1e30f, bottom = -1e30f;
    int lowest = root;
    for (int i = 0; i < static_cast<int>(f_.triangles.size()); ++i)
    {
      for (const auto& p : f_.triangles[i].p)
      {
        top = std::min(top, p.y);
        bottom = std::max(bottom, p.y);
      }
      if (region[i] == region[root] && centroid_[i].y > centroid_[lowest].y)
        lowest = i;
    }
    const float h = bottom - top;
    if (!(h > 0.f) || centroid_[lowest].y < bottom - p_.hip_reach * h)
      return;
    const float y_cut = bottom - static_cast<float>(p_.hip_height) * h;
    int best = -1;
    float best_dy = 1e30f;
    for (int c = lowest; tree_.parent[c] >= 0; c = tree_.parent[c])
    {
      const int u = tree_.parent[c];
      const FlowTriangle& t = f_.triangles[u];
      const int e = edgeIndex(u, c);
      const cv::Point2f d = t.p[(e + 1) % 3] - t.p[(e + 2) % 3];
      const float dy = std::abs(chordMid(u, c).y - y_cut);
      if (std::abs(d.x) >= std::abs(d.y) && dy < best_dy && tree_.sub[c] >= p_.min_part_fraction * total_ &&
          reaches(u, c, c, p_.elongation * cv::norm(d)))
      {
        best = c;
        best_dy = dy;
      }
    }
    if (best >= 0 && best_dy < 0.1f * h)
    {
      cut_[best] = 1;
      hip_cut_ = best;
    }
  }

  // A region below the torso that is no limb itself but carries two limbs (the pelvis between a waist cut and
  // the legs' cuts) or the hip cut's legs (a strip between a waist cut and the hip line) is torso: its cut is
  // undone. A sliver between two cuts of one limb is left to the folding.
  void keepPelvis()
  {
    const std::vector<int> region = label();
    const int n = static_cast<int>(f_.triangles.size()), root = tree_.order.front();
    std::vector<int> top(n, -1), children(n, 0);  // per region: its cut child triangle, limbs cut off below it
    std::vector<double> reach(n, 0.0), area(n, 0.0);
    std::vector<cv::Point2d> moment(n, cv::Point2d(0, 0));
    for (int c : tree_.order)
      if (tree_.parent[c] >= 0 && cut_[c])
      {
        top[region[c]] = c;
        children[region[tree_.parent[c]]] += c == hip_cut_ ? 2 : 1;
      }
    for (int i = 0; i < n; ++i)
    {
      const int r = region[i], c = top[r];
      if (c < 0)
        continue;
      const cv::Point2f g = centroid_[i];
      reach[r] = std::max(reach[r], static_cast<double>(cv::norm(g - chordMid(tree_.parent[c], c))));
      area[r] += f_.triangles[i].area;
      moment[r] += cv::Point2d(g.x, g.y) * f_.triangles[i].area;
    }
    const cv::Point2f ball = f_.triangles[root].center;
    for (int r = 0; r < n; ++r)
    {
      const int c = top[r];
      if (c < 0 || children[r] < 2 || region[tree_.parent[c]] != region[root] || !(area[r] > 0.0))
        continue;
      const double chord = chordLength(tree_.parent[c], c);
      const cv::Point2f g(static_cast<float>(moment[r].x / area[r]), static_cast<float>(moment[r].y / area[r]));
      if ((g - ball).dot(up_) < 0.f && reach[r] < p_.elongation * chord)
        cut_[c] = 0;
    }
  }

  std::vector<int> label() const
  {
    const int n = static_cast<int>(f_.triangles.size());
    std::vector<int> region(n, -1);
    int next = 0;
    for (int s : tree_.order)
    {
      const int u = tree_.parent[s];
      region[s] = (u < 0 || cut_[s]) ? next++ : region[u];
    }
    for (int i = 0; i < n; ++i)
      if (region[i] < 0)
        region[i] = next++;  // not reached from the root (another component of the figure)
    return region;
  }
};
}  // namespace

std::vector<int> narrowingRegions(const FlowDiscretization& flow, const NarrowingParams& params)
{
  if (flow.triangles.empty())
    return {};
  return Cutter(flow, params).regions();
}

}  // namespace torso_tracker
