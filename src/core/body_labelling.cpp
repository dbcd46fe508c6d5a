#include <torso_tracker/body_labelling.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace torso_tracker
{
namespace
{
cv::Point2f centre(const cv::Rect2f& r)
{
  return cv::Point2f(r.x + r.width / 2.f, r.y + r.height / 2.f);
}

// Prior of 6.1.3 for an upright figure, from the segment's location relative to the torso (x in torso
// widths from its centre line, y in torso heights from its centre, positive down).
BodyLabeller::Part priorPart(const cv::Point2f& rel, double compactness)
{
  // Image left/right: x < 0 is the image's left side.
  if (rel.y > 0.45f)
    return rel.x < 0.f ? BodyLabeller::LeftLeg : BodyLabeller::RightLeg;
  // Above the shoulders and near the centre line: the head (round: area close to its ball's).
  if (rel.y < -0.55f && std::abs(rel.x) < 0.6f && compactness < 2.5)
    return BodyLabeller::Head;
  return rel.x < 0.f ? BodyLabeller::LeftArm : BodyLabeller::RightArm;
}

BodyLabeller::Part otherSide(BodyLabeller::Part p)
{
  switch (p)
  {
    case BodyLabeller::LeftArm:
      return BodyLabeller::RightArm;
    case BodyLabeller::RightArm:
      return BodyLabeller::LeftArm;
    case BodyLabeller::LeftLeg:
      return BodyLabeller::RightLeg;
    case BodyLabeller::RightLeg:
      return BodyLabeller::LeftLeg;
    default:
      return p;
  }
}
}  // namespace

const char* BodyLabeller::name(Part p)
{
  static const char* names[kParts] = {"head", "arm", "arm", "leg", "leg"};
  return names[p];
}

double locationConfidence(const cv::Point2f& location, const std::deque<cv::Point2f>& window, double tolerance,
                          double floor)
{
  if (window.empty())
    return 1.0;
  cv::Point2f mean(0.f, 0.f);
  for (const auto& p : window)
    mean += p;
  mean *= 1.f / static_cast<float>(window.size());
  // The location l_i and the window's spread as distances from the mean location.
  double mu = 0.0, sq = 0.0;
  for (const auto& p : window)
  {
    const double d = cv::norm(p - mean);
    mu += d;
    sq += d * d;
  }
  const double m = static_cast<double>(window.size());
  mu /= m;
  const double sigma = std::max(std::sqrt(std::max(0.0, sq / m)), floor);
  mu = std::max(mu, floor);
  const double l = cv::norm(location - mean);
  if (l > tolerance * sigma)
    return 0.0;
  const double sem = sigma / std::sqrt(m);  // eq. 3.5 applied to locations
  return std::max(0.0, 1.0 - sem / mu);  // eq. 6.1
}

void BodyLabeller::setParams(const LabellingParams& params)
{
  if (params.window_size != params_.window_size)
    reset();
  params_ = params;
}

void BodyLabeller::reset()
{
  for (auto& w : window_)
    w.clear();
}

namespace
{
// A branch of the segment graph: the segments reached from one neighbour of the torso without crossing it.
struct Branch
{
  std::vector<int> segments;
  cv::Point2f attach;  // midpoint of the chord it shares with the torso
  cv::Rect2f box;
  cv::Point2f centroid;
  double area = 0.0;
  float radius = 0.f;  // largest ball of its segments
};

std::vector<Branch> torsoBranches(const Segmentation& seg, int torso)
{
  const int n = static_cast<int>(seg.segments.size());
  std::vector<std::vector<std::pair<int, const SegmentLink*>>> adj(n);
  for (const auto& l : seg.links)
    if (l.a >= 0 && l.b >= 0 && l.a < n && l.b < n)
    {
      adj[l.a].emplace_back(l.b, &l);
      adj[l.b].emplace_back(l.a, &l);
    }
  std::vector<char> seen(n, 0);
  seen[torso] = 1;
  std::vector<Branch> out;
  for (const auto& [first, link] : adj[torso])
  {
    if (seen[first])
      continue;
    Branch b;
    b.attach = (link->p + link->q) * 0.5f;
    std::vector<int> stack{first};
    seen[first] = 1;
    cv::Point2d moment(0, 0);
    while (!stack.empty())
    {
      const int s = stack.back();
      stack.pop_back();
      const Segment& sg = seg.segments[s];
      b.segments.push_back(s);
      b.box = b.area > 0.0 ? (b.box | sg.box) : sg.box;
      b.area += sg.area;
      moment += cv::Point2d(sg.centroid.x, sg.centroid.y) * sg.area;
      b.radius = std::max(b.radius, sg.ball_radius);
      for (const auto& [j, l] : adj[s])
        if (!seen[j])
        {
          seen[j] = 1;
          stack.push_back(j);
        }
    }
    b.centroid = b.area > 0.0 ? cv::Point2f(static_cast<float>(moment.x / b.area), static_cast<float>(moment.y / b.area))
                              : b.attach;
    out.push_back(std::move(b));
  }
  return out;
}
}  // namespace

// Labels from the figure (not from area ranks): each branch of the segment graph off the torso is a leg when
// it leaves the torso's lower half and reaches down to the feet, the head when it leaves the top near the
// torso's centre line going up and is compact, an arm otherwise. Image left/right picks the side.
// The torso's up direction: its outline's major axis, pointing up the image; the image's up when the axis is
// more than 60 degrees off vertical (arms merged into a torso make it wider than tall) or undefined.
cv::Point2f torsoUp(const Segment& torso)
{
  if (torso.outline.size() < 3)
    return {0.f, -1.f};
  const cv::Moments m = cv::moments(torso.outline);
  if (!(m.m00 != 0.0))
    return {0.f, -1.f};
  const double theta = 0.5 * std::atan2(2.0 * m.mu11, m.mu20 - m.mu02);  // major axis angle from x
  cv::Point2f a(static_cast<float>(std::cos(theta)), static_cast<float>(std::sin(theta)));
  if (a.y > 0.f)
    a = -a;
  return -a.y >= 0.5f ? a : cv::Point2f(0.f, -1.f);
}

// Lowest extent of segments along `up` relative to `origin` (the most negative projection of their outlines).
float lowest(const Segmentation& seg, const std::vector<int>& segments, const cv::Point2f& origin, const cv::Point2f& up)
{
  float low = std::numeric_limits<float>::max();
  for (int s : segments)
    for (const auto& p : seg.segments[static_cast<size_t>(s)].outline)
      low = std::min(low, (p - origin).dot(up));
  return low;
}

// Labels from the figure (not from area ranks), in the torso's frame (u up its axis, v across): each branch of
// the segment graph off the torso is a leg when it leaves the torso's lower half going down and reaches the
// feet, the head when it leaves the top near the centre line going up and is compact, an arm otherwise.
bool BodyLabeller::labelBranches(Segmentation& seg, int torso_index)
{
  const std::vector<Branch> branches = torsoBranches(seg, torso_index);
  if (branches.empty())
    return false;
  const Segment& t = seg.segments[static_cast<size_t>(torso_index)];
  const cv::Point2f up = torsoUp(t), across(-up.y, up.x);
  std::vector<int> all(seg.segments.size());
  std::iota(all.begin(), all.end(), 0);
  float t_low = 0.f, t_high = 0.f, t_left = 0.f, t_right = 0.f;
  for (const auto& p : t.outline)
  {
    t_low = std::min(t_low, (p - t.centroid).dot(up));
    t_high = std::max(t_high, (p - t.centroid).dot(up));
    t_left = std::min(t_left, (p - t.centroid).dot(across));
    t_right = std::max(t_right, (p - t.centroid).dot(across));
  }
  const float th = std::max(t_high - t_low, 1.f), tw = std::max(t_right - t_left, 1.f);
  const float figure_low = lowest(seg, all, t.centroid, up);
  const float feet = figure_low + 0.2f * (t_high - figure_low);
  std::vector<Part> part(branches.size(), kParts);
  int head = -1;
  double head_score = 0.0;
  for (size_t k = 0; k < branches.size(); ++k)
  {
    const Branch& b = branches[k];
    const cv::Point2f rel((b.attach - t.centroid).dot(across) / tw, (b.attach - t.centroid).dot(up) / th);
    const float dir = (b.centroid - b.attach).dot(up);
    // Image left/right (not the figure's): across points to the image's left of the torso when up is up.
    const bool image_left = (b.attach - t.centroid).x < 0.f;
    if (rel.y < 0.f && dir < 0.f && lowest(seg, b.segments, t.centroid, up) <= feet)
      part[k] = image_left ? LeftLeg : RightLeg;
    else
    {
      part[k] = image_left ? LeftArm : RightArm;
      const double ball = CV_PI * b.radius * b.radius;
      const double compactness = ball > 0.0 ? b.area / ball : 1e9;
      const double score = 1.0 - std::abs(rel.x) - 0.1 * compactness;
      if (rel.y > 0.f && dir > 0.f && std::abs(rel.x) < 0.35f && compactness < 4.0 && (head < 0 || score > head_score))
      {
        head = static_cast<int>(k);
        head_score = score;
      }
    }
  }
  if (head >= 0)
    part[static_cast<size_t>(head)] = Head;
  const cv::Point2f tc(t.box.x + t.box.width / 2.f, t.box.y + t.box.height / 2.f);
  for (size_t k = 0; k < branches.size(); ++k)
  {
    for (int s : branches[k].segments)
      seg.segments[static_cast<size_t>(s)].label = name(part[k]);
    // The part's back window (eq. 6.1) follows its location relative to the torso.
    auto& w = window_[part[k]];
    w.push_back(cv::Point2f((branches[k].centroid.x - tc.x) / tw, (branches[k].centroid.y - tc.y) / th));
    while (static_cast<int>(w.size()) > std::max(params_.window_size, 1))
      w.pop_front();
  }
  return true;
}

int BodyLabeller::torsoSegment(const Segmentation& seg, const TorsoEstimate& torso)
{
  int torso_index = torso.segment_index;
  if (torso_index >= 0 && torso_index < static_cast<int>(seg.segments.size()))
    return torso_index;
  torso_index = -1;
  float best = 0.f;
  for (size_t i = 0; i < seg.segments.size(); ++i)
  {
    const float overlap = (seg.segments[i].box & torso.box).area();
    if (overlap > best)
    {
      best = overlap;
      torso_index = static_cast<int>(i);
    }
  }
  return torso_index;
}

void BodyLabeller::label(Segmentation& seg, const TorsoEstimate& torso)
{
  for (auto& s : seg.segments)
    s.label.clear();
  if (!torso.valid || torso.box.width <= 0.f || torso.box.height <= 0.f || seg.segments.empty())
    return;
  const int torso_index = torsoSegment(seg, torso);
  if (torso_index >= 0)
    seg.segments[torso_index].label = "torso";
  if (torso_index >= 0 && labelBranches(seg, torso_index))
    return;
  labelByLocation(seg, torso, torso_index);
}

void BodyLabeller::labelByLocation(Segmentation& seg, const TorsoEstimate& torso, int torso_index)
{
  const cv::Point2f tc = centre(torso.box);
  struct Candidate
  {
    int index;
    cv::Point2f rel;
    Part prior;
    std::array<double, kParts> lc;
  };
  std::vector<Candidate> cands;
  for (size_t i = 0; i < seg.segments.size(); ++i)
  {
    if (static_cast<int>(i) == torso_index)
      continue;
    const Segment& s = seg.segments[i];
    const cv::Point2f rel((s.centroid.x - tc.x) / torso.box.width, (s.centroid.y - tc.y) / torso.box.height);
    const double ball = CV_PI * s.ball_radius * s.ball_radius;
    const double compactness = ball > 0.0 ? s.area / ball : 1e9;
    Candidate c{static_cast<int>(i), rel, priorPart(rel, compactness), {}};
    for (int p = 0; p < kParts; ++p)
      c.lc[p] = locationConfidence(rel, window_[p], params_.tolerance, 0.15);
    cands.push_back(c);
  }

  // Segment integration (6.1.2): a part's history can overrule the prior when the prior's location
  // confidence is 0 and another part's is not; with no support either way the label stays "".
  std::array<int, kParts> count{};
  std::vector<std::pair<double, size_t>> order;  // strongest evidence first, so the single head goes to the best
  for (size_t k = 0; k < cands.size(); ++k)
    order.emplace_back(-(cands[k].lc[cands[k].prior] + 1.0), k);
  std::sort(order.begin(), order.end());
  for (const auto& [key, k] : order)
  {
    const Candidate& c = cands[k];
    Part chosen = c.prior;
    bool known = true;
    if (!window_[c.prior].empty() && c.lc[c.prior] == 0.0)
    {
      int best = -1;
      for (int p = 0; p < kParts; ++p)
        if (c.lc[p] > 0.0 && (best < 0 || c.lc[p] > c.lc[best]))
          best = p;
      if (best >= 0)
        chosen = static_cast<Part>(best);
      else
        known = window_[c.prior].size() < static_cast<size_t>(params_.window_size);  // history not built yet
    }
    if (count[chosen] > 0)
    {
      // Taken: a second "head" above the shoulders is a raised hand; a second left arm is the right one
      // crossing over.
      chosen = chosen == Head ? (c.rel.x < 0.f ? LeftArm : RightArm) : otherSide(chosen);
      if (count[chosen] > 0)
        known = false;
    }
    if (!known)
      continue;
    ++count[chosen];
    seg.segments[c.index].label = name(chosen);
    auto& w = window_[chosen];
    w.push_back(c.rel);
    while (static_cast<int>(w.size()) > std::max(params_.window_size, 1))
      w.pop_front();
  }
}

}  // namespace torso_tracker
