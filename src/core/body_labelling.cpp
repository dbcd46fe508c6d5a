#include <torso_tracker/body_labelling.hpp>

#include <algorithm>
#include <cmath>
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

void BodyLabeller::label(Segmentation& seg, const TorsoEstimate& torso)
{
  for (auto& s : seg.segments)
    s.label.clear();
  if (!torso.valid || torso.box.width <= 0.f || torso.box.height <= 0.f || seg.segments.empty())
    return;
  // The torso's segment: the tracker's, or the one that overlaps the torso box most.
  int torso_index = torso.segment_index;
  if (torso_index < 0 || torso_index >= static_cast<int>(seg.segments.size()))
  {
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
  }
  if (torso_index >= 0)
    seg.segments[torso_index].label = "torso";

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
