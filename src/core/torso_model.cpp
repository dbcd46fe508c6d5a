// Torso identification over time (thesis 3.5.3, 4.4.3, 4.6.2-4.6.3).
#include <torso_tracker/torso_model.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace torso_tracker
{
namespace
{
// Confidence of a first frame: one observation, nothing to compare it with.
constexpr float kInitConfidence = 0.5f;
// 4.6.2: a combined segment is accepted at half the normal confidence.
constexpr double kCombinedScale = 0.5;
// Both candidates failed but the model matched the contour: a synthesised torso, below any combined one.
constexpr float kMatchedConfidence = 0.25f;
// Both candidates failed and no good match placed the model: the box is only the window's memory.
constexpr float kHeldConfidence = 0.1f;
// Lowest factor a bad match applies, so that a valid estimate keeps a non-zero confidence.
constexpr double kMinMatchFactor = 0.1;
// Margin of the distance map beyond the searched region: distances up to this many px are exact.
constexpr int kDistanceMargin = 6;

bool insideInclusive(const cv::Rect2f& box, const cv::Point2f& p)
{
  return p.x >= box.x && p.x <= box.x + box.width && p.y >= box.y && p.y <= box.y + box.height;
}

// The figure's contours carry the torso vertices and the distance map. Without them (a segmentation
// that did not fill them in), the segments' outlines stand in: ordered loops, though with inner chords.
const std::vector<std::vector<cv::Point2f>>& figureContours(const Segmentation& seg,
                                                            std::vector<std::vector<cv::Point2f>>& fallback)
{
  if (!seg.contours.empty())
    return seg.contours;
  fallback.clear();
  for (const auto& s : seg.segments)
    fallback.push_back(s.outline);
  return fallback;
}

// The matching template: the contour vertices in the box grown by a pixel, so that a side lying on the
// box edge is not lost to a sub-pixel offset of the box.
std::vector<cv::Point2f> templateVertices(const std::vector<std::vector<cv::Point2f>>& contours, const cv::Rect2f& box)
{
  return verticesInBox(contours, cv::Rect2f(box.x - 1.f, box.y - 1.f, box.width + 2.f, box.height + 2.f));
}

cv::Rect2f unite(const cv::Rect2f& a, const cv::Rect2f& b)
{
  const float x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const float x1 = std::max(a.x + a.width, b.x + b.width), y1 = std::max(a.y + a.height, b.y + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

// 1 for a perfect match, 1/2 at max_match_distance, falling further beyond it.
double matchFactor(double distance, double max_distance)
{
  if (!(distance >= 0.0))
    return 1.0;  // not evaluated: no evidence either way
  if (!std::isfinite(distance))
    return kMinMatchFactor;
  if (max_distance <= 0.0)
    return distance <= 0.0 ? 1.0 : kMinMatchFactor;
  const double q = distance / max_distance;
  return std::max(kMinMatchFactor, 1.0 / (1.0 + q * q));
}

void meanAndSigma(const std::vector<double>& v, double& mu, double& sigma)
{
  mu = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double ss = 0.0;
  for (double a : v)
    ss += (a - mu) * (a - mu);
  sigma = std::sqrt(ss / static_cast<double>(v.size()));  // population deviation, as in 3.5
}

// Region of the distance map: where the shifted template can land, plus a margin, within the figure.
cv::Rect matchRoi(const std::vector<cv::Point2f>& model, cv::Point predicted, int radius,
                  const std::vector<std::vector<cv::Point2f>>& contours, const cv::Rect& figure_box)
{
  cv::Rect2f m = cv::boundingRect(model);
  const int reach = radius + kDistanceMargin;
  cv::Rect templ(cvFloor(m.x) + predicted.x - reach, cvFloor(m.y) + predicted.y - reach,
                 cvCeil(m.width) + 2 * reach + 2, cvCeil(m.height) + 2 * reach + 2);
  cv::Rect figure = figure_box;
  for (const auto& c : contours)
    if (!c.empty())
    {
      const cv::Rect2f b = cv::boundingRect(c);
      const cv::Rect cb(cvFloor(b.x), cvFloor(b.y), cvCeil(b.width) + 2, cvCeil(b.height) + 2);
      figure = figure.area() > 0 ? (figure | cb) : cb;
    }
  if (figure.area() <= 0)
    return cv::Rect();
  figure.x -= reach;
  figure.y -= reach;
  figure.width += 2 * reach;
  figure.height += 2 * reach;
  return templ & figure;
}
// The silhouette's run through column cx at each row y0..y1: the nearest contour crossings left and right of
// cx, for the rows with an odd count of crossings left of it. Each edge visits only the rows it crosses
// (O(edges + rows), not their product); the same crossings, so the same runs, as testing every edge per row.
void rowRuns(const std::vector<std::vector<cv::Point2f>>& contours, int y0, int y1, float cx, std::vector<float>& lefts,
             std::vector<float>& rights)
{
  if (y1 < y0)
    return;
  const size_t rows = static_cast<size_t>(y1 - y0) + 1;
  std::vector<float> l(rows, std::numeric_limits<float>::lowest()), rt(rows, std::numeric_limits<float>::max());
  std::vector<int> crossings_left(rows, 0);
  const double rows_lo = static_cast<double>(y0), rows_hi = static_cast<double>(y1);
  for (const auto& c : contours)
    for (size_t i = 0, n = c.size(); n >= 3 && i < n; ++i)
    {
      const cv::Point2f& a = c[i];
      const cv::Point2f& b = c[i + 1 < n ? i + 1 : 0];
      if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y))
        continue;  // its crossing would not be finite
      // Rows yc with lo <= yc < hi (half-open: a vertex on the row counts once).
      const float lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
      if (static_cast<double>(hi) < rows_lo || static_cast<double>(lo) > rows_hi)
        continue;  // last < y0 or first > y1 below
      const double first = std::max(static_cast<double>(y0), std::ceil(static_cast<double>(lo)));
      const double last = std::min(static_cast<double>(y1), std::ceil(static_cast<double>(hi)) - 1.0);
      if (first > last)
        continue;
      for (int y = static_cast<int>(first); y <= static_cast<int>(last); ++y)
      {
        const float yc = static_cast<float>(y);
        if ((a.y > yc) == (b.y > yc))
          continue;
        const float x = a.x + (yc - a.y) / (b.y - a.y) * (b.x - a.x);
        if (!std::isfinite(x))
          continue;
        const size_t r = static_cast<size_t>(y - y0);
        if (x < cx)
        {
          ++crossings_left[r];
          l[r] = std::max(l[r], x);
        }
        else
          rt[r] = std::min(rt[r], x);
      }
    }
  for (size_t r = 0; r < rows; ++r)
    if (crossings_left[r] % 2 == 1 && rt[r] < std::numeric_limits<float>::max())
    {
      lefts.push_back(l[r]);
      rights.push_back(rt[r]);
    }
}

struct Matched
{
  MatchResult result;
  cv::Point shift;  ///< in image px
};

Matched match(DistanceMap& map, const std::vector<cv::Point2f>& model, cv::Point predicted, int radius,
              const std::vector<std::vector<cv::Point2f>>& contours, const cv::Rect& figure_box, const TrackerParams& p)
{
  map.build(contours, matchRoi(model, predicted, radius, contours, figure_box));
  Matched out;
  out.result = searchTranslation(map, model, predicted, radius, p.hausdorff_fraction, p.accept_distance, true);
  out.shift = out.result.shift;
  return out;
}

// The same on the image scaled by 1 / k: model, contours and prediction in grid px, the shift back in image px.
Matched matchCoarse(DistanceMap& map, const std::vector<cv::Point2f>& model, cv::Point predicted, int radius,
                    const std::vector<std::vector<cv::Point2f>>& contours, const cv::Rect& figure_box,
                    const TrackerParams& p, double k)
{
  const float f = static_cast<float>(1.0 / k);
  thread_local std::vector<cv::Point2f> model_buf;
  thread_local std::vector<std::vector<cv::Point2f>> contours_buf;
  std::vector<cv::Point2f>& coarse_model = model_buf;  // one TLS lookup, not one per point
  std::vector<std::vector<cv::Point2f>>& coarse_contours = contours_buf;
  coarse_model.clear();
  for (const auto& q : model)
    coarse_model.push_back(q * f);
  coarse_contours.resize(contours.size());
  for (size_t i = 0; i < contours.size(); ++i)
  {
    coarse_contours[i].clear();
    for (const auto& q : contours[i])
      coarse_contours[i].push_back(q * f);
  }
  const cv::Rect box(cvFloor(figure_box.x / k), cvFloor(figure_box.y / k), cvCeil(figure_box.width / k) + 1,
                     cvCeil(figure_box.height / k) + 1);
  const cv::Point at(cvRound(predicted.x / k), cvRound(predicted.y / k));
  Matched out = match(map, coarse_model, at, radius, coarse_contours, figure_box.area() > 0 ? box : cv::Rect(), p);
  out.shift = cv::Point(cvRound(out.result.shift.x * k), cvRound(out.result.shift.y * k));
  return out;
}
}  // namespace

double standardErrorOfMean(const std::vector<double>& areas)
{
  if (areas.empty())
    return 0.0;
  double mu, sigma;
  meanAndSigma(areas, mu, sigma);
  return sigma / std::sqrt(static_cast<double>(areas.size()));  // equation 3.5
}

double areaConfidence(double area, const std::vector<double>& window_areas, double tolerance)
{
  return areaConfidence(area, window_areas, tolerance, 0.0);
}

double areaConfidence(double area, const std::vector<double>& window_areas, double tolerance,
                      double min_relative_sigma)
{
  if (!std::isfinite(area) || area < 0.0)
    return 0.0;
  if (window_areas.empty())
    return 1.0;  // no history to contradict the observation
  double mu, sigma;
  meanAndSigma(window_areas, mu, sigma);
  if (!(mu > 0.0))
    return 0.0;  // a window of zero-area torsos confirms nothing (and 1 - SEM/mu is undefined)
  sigma = std::max(sigma, std::max(0.0, min_relative_sigma) * mu);
  // Equation 3.6: inside mu +- t*sigma (boundary inclusive) the frame scores 1 - SEM/mu, else 0.
  if (std::abs(area - mu) > std::max(0.0, tolerance) * sigma)
    return 0.0;
  const double sem = sigma / std::sqrt(static_cast<double>(window_areas.size()));  // equation 3.5
  return std::clamp(1.0 - sem / mu, 0.0, 1.0);
}

cv::Rect2f weightedBox(const std::vector<cv::Rect2f>& boxes, const std::vector<double>& weights)
{
  if (boxes.size() != weights.size())
    throw std::invalid_argument("weightedBox: boxes and weights differ in size");
  double sum = 0.0;
  for (double w : weights)
    if (w > 0.0)  // negative (and NaN) weights count as zero
      sum += w;
  if (!(sum > 0.0))
    return cv::Rect2f();
  // Equation 3.7: mnx = s * sum(ac_j * mnx_j) with s = 1 / sum(ac_j); likewise mny, mxx, mxy.
  const double s = 1.0 / sum;
  double mnx = 0, mny = 0, mxx = 0, mxy = 0;
  for (size_t j = 0; j < boxes.size(); ++j)
  {
    if (!(weights[j] > 0.0))
      continue;
    const double w = s * weights[j];
    mnx += w * boxes[j].x;
    mny += w * boxes[j].y;
    mxx += w * (boxes[j].x + boxes[j].width);
    mxy += w * (boxes[j].y + boxes[j].height);
  }
  return cv::Rect2f(static_cast<float>(mnx), static_cast<float>(mny), static_cast<float>(mxx - mnx),
                    static_cast<float>(mxy - mny));
}

Segment combineSegments(const Segment& a, const Segment& b)
{
  Segment c;
  c.area = a.area + b.area;
  c.box = unite(a.box, b.box);
  c.core_box = unite(a.core_box, b.core_box);
  c.samples = a.samples;
  c.samples.insert(c.samples.end(), b.samples.begin(), b.samples.end());
  c.outline = a.outline;  // two loops concatenated: informative only, not a simple polygon
  c.outline.insert(c.outline.end(), b.outline.begin(), b.outline.end());
  if (c.area > 0.0)
    c.centroid = (a.centroid * static_cast<float>(a.area) + b.centroid * static_cast<float>(b.area)) *
                 static_cast<float>(1.0 / c.area);
  else
    c.centroid = (a.centroid + b.centroid) * 0.5f;
  const Segment& big = a.area >= b.area ? a : b;
  c.ball_center = big.ball_center;
  c.ball_radius = big.ball_radius;
  c.label = "";
  return c;
}

std::vector<cv::Point2f> verticesInBox(const std::vector<std::vector<cv::Point2f>>& contours, const cv::Rect2f& box)
{
  std::vector<cv::Point2f> out;
  for (const auto& c : contours)
    for (const auto& p : c)
      if (insideInclusive(box, p))
        out.push_back(p);
  return out;
}

cv::Rect2f driftCorrection(const cv::Rect2f& box, const std::vector<std::vector<cv::Point2f>>& contours)
{
  // 4.6.3: the gap between each side of the box and the contour running along that side, inside the
  // box. A vertex counts for the left/right sides where the contour runs vertically through it (and for
  // top/bottom where it runs horizontally), so that the shoulder line crossing a lagging box's side is
  // not taken for the torso's side; it counts for the side of the half of the box it lies in.
  const float cx = box.x + 0.5f * box.width, cy = box.y + 0.5f * box.height;
  float left = std::numeric_limits<float>::max(), top = left;
  float right = std::numeric_limits<float>::lowest(), bottom = right;
  for (const auto& c : contours)
  {
    const size_t n = c.size();
    if (n < 3)
      continue;  // isolated points have no direction
    for (size_t i = 0; i < n; ++i)
    {
      const cv::Point2f& p = c[i];
      if (!insideInclusive(box, p))
        continue;
      const cv::Point2f t = c[(i + 1) % n] - c[(i + n - 1) % n];
      if (std::abs(t.y) > std::abs(t.x))
      {
        if (p.x <= cx)
          left = std::min(left, p.x);
        else
          right = std::max(right, p.x);
      }
      else if (std::abs(t.x) > std::abs(t.y))
      {
        if (p.y <= cy)
          top = std::min(top, p.y);
        else
          bottom = std::max(bottom, p.y);
      }
    }
  }
  // Gaps (positive: the contour is further right / down); a side without such a vertex has no evidence.
  const float gl = left <= cx ? left - box.x : 0.f, gr = right > cx ? right - (box.x + box.width) : 0.f;
  const float gt = top <= cy ? top - box.y : 0.f, gb = bottom > cy ? bottom - (box.y + box.height) : 0.f;
  // Shift by half the gaps: half the distance when one side is off, centred when both are.
  return {box.x + 0.5f * (gl + gr), box.y + 0.5f * (gt + gb), box.width, box.height};
}

cv::Rect2f regressBox(const std::vector<double>& stamps, const std::vector<cv::Rect2f>& boxes, double at)
{
  if (stamps.size() != boxes.size())
    throw std::invalid_argument("regressBox: stamps and boxes differ in size");
  if (boxes.empty())
    return cv::Rect2f();
  const double n = static_cast<double>(boxes.size());
  const double tbar = std::accumulate(stamps.begin(), stamps.end(), 0.0) / n;
  double stt = 0.0;
  for (double t : stamps)
    stt += (t - tbar) * (t - tbar);
  // 4.4.3.2: a least-squares line per corner coordinate; evaluated at the current time it has no lag on
  // a constant velocity.
  double coef[4][2] = {};  // per coordinate: mean, slope numerator
  for (size_t i = 0; i < boxes.size(); ++i)
  {
    const double v[4] = {boxes[i].x, boxes[i].y, boxes[i].x + boxes[i].width, boxes[i].y + boxes[i].height};
    for (int c = 0; c < 4; ++c)
      coef[c][0] += v[c] / n;
  }
  for (size_t i = 0; i < boxes.size(); ++i)
  {
    const double v[4] = {boxes[i].x, boxes[i].y, boxes[i].x + boxes[i].width, boxes[i].y + boxes[i].height};
    for (int c = 0; c < 4; ++c)
      coef[c][1] += (stamps[i] - tbar) * (v[c] - coef[c][0]);
  }
  // Relative threshold: stamps that are all (numerically) equal give the mean.
  const bool has_slope = stt > 1e-12 * std::max(1.0, tbar * tbar);
  double out[4];
  for (int c = 0; c < 4; ++c)
    out[c] = coef[c][0] + (has_slope ? coef[c][1] / stt * (at - tbar) : 0.0);
  return cv::Rect2f(static_cast<float>(out[0]), static_cast<float>(out[1]),
                    static_cast<float>(std::max(0.0, out[2] - out[0])),
                    static_cast<float>(std::max(0.0, out[3] - out[1])));
}

namespace
{
// The highest y reached from `from` going straight up inside the contours, over kColumns columns within
// +- band of it; from.y when no column has `from` inside. One pass over the edges for all columns: an edge with
// both ends right of the rightmost column, or both not right of the leftmost, crosses none of them (the test
// below, per column, skips it); the others are tested per column in the same order, so the same numbers.
float highestReached(const std::vector<std::vector<cv::Point2f>>& contours, const cv::Point2f& from, float band)
{
  constexpr int kColumns = 7;
  float xs[kColumns];
  int above[kColumns];
  float nearest[kColumns];  // the crossing just above from.y
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (int k = 0; k < kColumns; ++k)
  {
    xs[k] = from.x + band * (2.f * static_cast<float>(k) / (kColumns - 1) - 1.f);
    above[k] = 0;
    nearest[k] = std::numeric_limits<float>::lowest();
    lo = std::min(lo, xs[k]);
    hi = std::max(hi, xs[k]);
  }
  for (const auto& c : contours)
  {
    const size_t n = c.size();
    if (n < 3)
      continue;
    for (size_t i = 0; i < n; ++i)
    {
      const cv::Point2f& a = c[i];
      const cv::Point2f& b = c[i + 1 < n ? i + 1 : 0];
      if ((a.x > hi && b.x > hi) || (!(a.x > lo) && !(b.x > lo)))
        continue;  // (a.x > x) == (b.x > x) for every column x in [lo, hi]
      for (int k = 0; k < kColumns; ++k)
      {
        const float x = xs[k];
        if ((a.x > x) == (b.x > x))
          continue;  // half-open: a vertex on the column counts once
        const float y = a.y + (x - a.x) / (b.x - a.x) * (b.y - a.y);
        if (!std::isfinite(y) || !(y < from.y))
          continue;
        ++above[k];
        nearest[k] = std::max(nearest[k], y);
      }
    }
  }
  float best = from.y;
  for (int k = 0; k < kColumns; ++k)
    if (above[k] % 2 == 1)
      best = std::min(best, nearest[k]);
  return best;
}

// bodyProportionBox of an upright figure: the ball (center, r) of the torso segment, `core` its equivalent
// rectangle (empty: centred on the ball, as wide as the cap).
cv::Rect2f uprightProportionBox(const std::vector<std::vector<cv::Point2f>>& contours, const cv::Point2f& center,
                                float r, const cv::Rect2f& core, const TrackerParams& params, const FigureHeight& height)
{
  const float band = static_cast<float>(std::max(0.0, params.head_band)) * r;
  float top = std::numeric_limits<float>::max(), top_any = top, bottom = std::numeric_limits<float>::lowest();
  for (const auto& c : contours)
    for (const auto& p : c)
    {
      if (!std::isfinite(p.x) || !std::isfinite(p.y))
        continue;
      top_any = std::min(top_any, p.y);
      bottom = std::max(bottom, p.y);
      if (std::abs(p.x - center.x) <= band)
        top = std::min(top, p.y);
    }
  if (top > bottom)
    top = top_any;  // no vertex in the ball's column: the figure's top
  // Hands raised over the head are in the band too, but background lies between them and the head: the top is
  // where the figure ends going up from the ball (training seeds: tharp 0.73 -> 0.80 on true silhouettes).
  const float reached = highestReached(contours, center, band);
  if (reached < center.y)
    top = std::max(top, reached);
  if (!(bottom > top))
    return cv::Rect2f();
  if (height.measured)
    *height.measured = cv::Vec3f(top, bottom, center.y);
  const float h = std::max(bottom - top, height.standing);
  const float cx = core.area() > 0.f ? core.x + 0.5f * core.width : center.x;
  const float cap = 2.f * static_cast<float>(std::max(0.0, params.torso_half_width)) * r;
  const float w = core.area() > 0.f ? std::min(core.width, cap) : cap;
  const float y0 = top + static_cast<float>(params.torso_top) * h, y1 = top + static_cast<float>(params.torso_bottom) * h;
  if (!(w > 0.f) || !(y1 > y0))
    return cv::Rect2f();
  float left = cx - 0.5f * w, right = cx + 0.5f * w;
  const double rw = std::clamp(params.run_weight, 0.0, 1.0);
  if (rw > 0.0)
  {
    // The torso's own width at each row: the segment's moments carry arms merged into it and the ball only
    // the narrowest part; the silhouette's run through the centre column is the body at that height.
    std::vector<float> lefts, rights;
    rowRuns(contours, static_cast<int>(std::ceil(y0)), static_cast<int>(std::floor(y1)), cx, lefts, rights);
    if (lefts.size() >= 3)
    {
      // NaN would reach the size_t casts below: validateParams() refuses it, a direct core caller may not.
      const double q = std::isnan(params.run_quantile) ? 0.5 : std::clamp(params.run_quantile, 0.0, 1.0);
      auto quantile = [](std::vector<float>& v, double f) {
        std::sort(v.begin(), v.end());
        const double pos = f * static_cast<double>(v.size() - 1);
        const size_t i = static_cast<size_t>(std::floor(pos));
        const size_t j = std::min(i + 1, v.size() - 1);
        return static_cast<float>(v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]));
      };
      const float run_left = quantile(lefts, 1.0 - q), run_right = quantile(rights, q);
      if (run_right > run_left)
      {
        left = static_cast<float>(rw * run_left + (1.0 - rw) * left);
        right = static_cast<float>(rw * run_right + (1.0 - rw) * right);
      }
    }
  }
  return {left, y0, right - left, y1 - y0};
}

cv::Point2f rotated(const cv::Point2f& p, const cv::Point2f& c, float cos_a, float sin_a)
{
  const cv::Point2f d = p - c;
  return {c.x + cos_a * d.x - sin_a * d.y, c.y + sin_a * d.x + cos_a * d.y};
}

// The upright box of a figure turned by -lean about `center` (its box in the body's own frame).
cv::Rect2f bodyFrameBox(const std::vector<std::vector<cv::Point2f>>& contours, const cv::Point2f& center, float r,
                        float lean, const TrackerParams& params, const FigureHeight& height = FigureHeight())
{
  const float c = std::cos(lean), sn = std::sin(lean);
  std::vector<std::vector<cv::Point2f>> upright(contours.size());
  for (size_t i = 0; i < contours.size(); ++i)
  {
    upright[i].reserve(contours[i].size());
    for (const auto& p : contours[i])
      upright[i].push_back(rotated(p, center, c, -sn));
  }
  return uprightProportionBox(upright, center, r, cv::Rect2f(), params, height);
}

// A leaning body (squats, bows, rolls): the box in the body's frame turned back; its bounding box is the
// torso's, as the ground truth's is of the leaning torso.
cv::Rect2f leaningProportionBox(const std::vector<std::vector<cv::Point2f>>& contours, const cv::Point2f& center,
                                float r, float lean, const TrackerParams& params, const FigureHeight& height)
{
  const cv::Rect2f b = bodyFrameBox(contours, center, r, lean, params, height);
  if (!(b.area() > 0.f))
    return b;
  const float c = std::cos(lean), sn = std::sin(lean);
  const cv::Point2f corners[4] = {b.tl(), {b.x + b.width, b.y}, {b.x, b.y + b.height}, b.br()};
  float x0 = std::numeric_limits<float>::max(), y0 = x0, x1 = std::numeric_limits<float>::lowest(), y1 = x1;
  for (const auto& q : corners)
  {
    const cv::Point2f p = rotated(q, center, c, sn);
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

// The segment with the largest ball (-1 when none has one).
int thickestSegment(const Segmentation& seg)
{
  int best = -1;
  for (int i = 0; i < static_cast<int>(seg.segments.size()); ++i)
    if (seg.segments[i].ball_radius > 0.f && std::isfinite(seg.segments[i].ball_radius) &&
        (best < 0 || seg.segments[i].ball_radius > seg.segments[best].ball_radius))
      best = i;
  return best;
}

// How far the figure leans [rad, positive: its top towards +x]; 0 when it is upright within lean_min_angle or
// its thick part has no clear direction.
float leanOf(const Segmentation& seg, const TrackerParams& params)
{
  constexpr float kMinElongation = 1.5f;  // variance ratio; a rounder thick part gives no reliable axis
  if (!(seg.body_elongation >= kMinElongation) || !(params.lean_min_angle < 90.0))
    return 0.f;
  const float lean = std::atan2(seg.body_axis.x, -seg.body_axis.y);
  const float min_lean = static_cast<float>(std::max(0.0, params.lean_min_angle) * CV_PI / 180.0);
  return std::isfinite(lean) && std::abs(lean) >= min_lean ? lean : 0.f;
}
}  // namespace

cv::Rect2f bodyProportionBox(const Segmentation& seg, const TrackerParams& params, int* index, const FigureHeight& height)
{
  if (index)
    *index = -1;
  // Measured on the standard evaluation set: the equivalent rectangle of the largest segment scores 0.50 mean
  // IoU, the best of all segments' rectangles (an oracle) only 0.56, since the torso segment carries neck,
  // pelvis and often a leg or an arm. The figure's proportions are steadier: the true torso spans 0.17-0.19
  // to 0.48-0.52 of the figure's height, and is about 2.1 ball radii wide.
  const int best = thickestSegment(seg);
  if (best < 0)
    return cv::Rect2f();
  const Segment& s = seg.segments[static_cast<size_t>(best)];
  std::vector<std::vector<cv::Point2f>> fallback;
  const auto& contours = figureContours(seg, fallback);
  const float lean = leanOf(seg, params);
  const cv::Rect2f box = lean == 0.f ? uprightProportionBox(contours, s.ball_center, s.ball_radius,
                                                             s.core_box.area() > 0.f ? s.core_box : s.box, params, height)
                                     : leaningProportionBox(contours, s.ball_center, s.ball_radius, lean, params, height);
  if (index && box.area() > 0.f)
    *index = best;
  return box;
}

LeaningBox leaningTorsoBox(const Segmentation& seg, const TrackerParams& params)
{
  LeaningBox out;
  out.lean = leanOf(seg, params);
  const int best = thickestSegment(seg);
  if (out.lean == 0.f || best < 0)
    return LeaningBox();
  const Segment& s = seg.segments[static_cast<size_t>(best)];
  std::vector<std::vector<cv::Point2f>> fallback;
  out.pivot = s.ball_center;
  out.box = bodyFrameBox(figureContours(seg, fallback), s.ball_center, s.ball_radius, out.lean, params);
  return out;
}

TorsoTracker::TorsoTracker(const TrackerParams& params) : params_(params) {}

void TorsoTracker::setParams(const TrackerParams& params)
{
  const bool window_changed = params.window_size != params_.window_size;
  params_ = params;
  if (window_changed)
    reset();  // entries were weighed for another window length
}

// The body-proportion box, measured against the height the figure stood at while it bends its knees.
cv::Rect2f TorsoTracker::standingBox(const Segmentation& seg, int* index)
{
  cv::Vec3f span(0.f, 0.f, 0.f);
  const cv::Rect2f box = bodyProportionBox(seg, params_, index, FigureHeight{0.f, &span});
  const float standing = standing_.update(span[0], span[1], span[2], static_cast<float>(params_.bend_tolerance));
  return standing > span[1] - span[0] ? bodyProportionBox(seg, params_, index, FigureHeight{standing, nullptr}) : box;
}

float StandingHeight::update(float top, float bottom, float ball_y, float tolerance)
{
  constexpr float kMinShare = 0.5f;  // shorter than this share of the standing height: not a bend (occlusion, a new figure)
  constexpr float kMinBend = 0.92f;  // a stride or a nod shortens a figure less than this
  constexpr float kBallShare = 0.5f; // the torso comes down with the head (not the hands coming down over it)
  const float h = bottom - top;
  if (!(h > 0.f) || !(tolerance > 0.f))
  {
    reset();
    return std::max(h, 0.f);
  }
  const bool feet_stayed = height_ > 0.f && std::abs(bottom - bottom_) <= tolerance * height_;
  if (feet_stayed && h < kMinBend * height_ && h >= kMinShare * height_ && ball_y - ball_y_ >= kBallShare * (height_ - h))
    return height_;  // the feet stayed, the head and the torso came down
  if (!feet_stayed || h >= height_)
  {
    height_ = h;
    bottom_ = bottom;
    ball_y_ = ball_y;
  }
  return h;
}

void StandingHeight::reset()
{
  height_ = 0.f;
  bottom_ = 0.f;
  ball_y_ = 0.f;
}

void TorsoTracker::reset()
{
  standing_.reset();
  window_.clear();
  aligned_.clear();
  has_stamp_ = false;
  last_stamp_ = 0.0;
  missed_frames_ = 0;
  model_vertices_.clear();
  model_box_ = cv::Rect2f();
  motion_at_.clear();
  motion_ = cv::Point2f();
  last_shift_ = cv::Point();
}

TorsoEstimate TorsoTracker::initialise(const Segmentation& seg, int largest, double stamp)
{
  std::vector<std::vector<cv::Point2f>> fallback;
  const auto& contours = figureContours(seg, fallback);
  const Segment& s = seg.segments[static_cast<size_t>(largest)];
  window_.clear();
  aligned_.clear();
  motion_at_.clear();
  motion_ = cv::Point2f();
  last_shift_ = cv::Point();
  const cv::Rect2f box = modelBox(s);
  window_.push_back(WindowEntry{stamp, s.area, kInitConfidence, box});
  aligned_.push_back(box);
  motion_at_.push_back(motion_);

  TorsoEstimate est;
  est.valid = true;
  est.box = box;
  est.confidence = kInitConfidence;
  est.segment_index = largest;
  est.source = "init";
  if (params_.method == TrackerMethod::Improved)
  {
    int index = -1;
    const cv::Rect2f refined = bodyProportionBox(seg, params_, &index);
    if (refined.area() > 0.f)
    {
      est.box = refined;
      est.segment_index = index;
    }
  }
  est.vertices = verticesInBox(contours, est.box);
  model_vertices_ = templateVertices(contours, est.box);
  model_box_ = est.box;
  return est;
}

namespace
{
// The largest and second-largest segments by area (the input is documented as sorted; do not depend on it).
std::pair<int, int> largestTwo(const std::vector<Segment>& segs)
{
  int first = 0, second = -1;
  for (int i = 1; i < static_cast<int>(segs.size()); ++i)
  {
    if (segs[i].area > segs[first].area)
    {
      second = first;
      first = i;
    }
    else if (second < 0 || segs[i].area > segs[second].area)
      second = i;
  }
  return {first, second};
}

double frameConfidence(const TorsoTracker::Measurement& m, const TorsoTracker::MatchStep& match)
{
  const double base = m.measured ? m.confidence : match.good ? kMatchedConfidence : kHeldConfidence;
  return base * match.factor;
}
}  // namespace

bool TorsoTracker::skipFrame(const Segmentation& segmentation, double stamp, TorsoEstimate& est)
{
  if (!std::isfinite(stamp))
    return true;  // an unusable stamp: refuse the frame, keep the state
  if (has_stamp_ && stamp < last_stamp_)
  {
    reset();
    est.reset = true;
  }
  last_stamp_ = stamp;
  has_stamp_ = true;
  if (segmentation.has_figure())
  {
    missed_frames_ = 0;
    return false;
  }
  ++missed_frames_;
  if (!window_.empty() && missed_frames_ >= params_.max_missed_frames)
  {
    reset();
    est.reset = true;
  }
  return true;  // valid = false, confidence 0; the window is kept (unless reset just now)
}

// Matching (3.5.3.2, 4.4.3.2): last frame's torso vertices against this frame's contour give the figure's
// translation since then. It aligns the window's boxes to the current frame, which is what removes the drift
// of the back-window mean (3.5.3.2) without trusting this frame's segments.
TorsoTracker::MatchStep TorsoTracker::matchFigure(const Segmentation& segmentation, const Contours& contours,
                                                  TorsoEstimate& est)
{
  MatchStep step;
  if (!params_.use_matching || model_vertices_.empty())
    return step;
  const int radius = std::max(0, params_.search_radius);
  const double k = segmentation.sample_scale > 1.0 ? segmentation.sample_scale : 1.0;
  // A figure sampled k times sparser (taller than the sampling's reference height) is matched on a grid k
  // times coarser: the same search as at the reference height. Distances stay in grid px.
  const Matched matched = k == 1.0 ? match(map_, model_vertices_, last_shift_, radius, contours, segmentation.figure_box, params_)
                                   : matchCoarse(map_, model_vertices_, last_shift_, radius, contours,
                                                 segmentation.figure_box, params_, k);
  const MatchResult& m = matched.result;
  const cv::Point predicted = last_shift_;  // constant velocity
  // The image region the model box swept over the searched translations.
  const int reach = cvRound(radius * k);
  est.search_window = cv::Rect(cvFloor(model_box_.x) + predicted.x - reach, cvFloor(model_box_.y) + predicted.y - reach,
                               cvCeil(model_box_.width) + 2 * reach + 1, cvCeil(model_box_.height) + 2 * reach + 1);
  if (m.distance >= 0.0)
  {
    step.factor = matchFactor(m.distance, params_.max_match_distance);
    step.good = m.distance <= params_.max_match_distance;
  }
  if (step.good)
    est.match_distance = m.distance;
  // A bad match says nothing about the motion: extrapolate this frame at constant velocity, but predict
  // no motion for the next, so that a run of bad matches does not carry the window away.
  step.shift = step.good ? matched.shift : predicted;
  last_shift_ = step.good ? matched.shift : cv::Point();
  return step;
}

// Area statistics over the accepted frames of the window (3.5, 3.6); rejected frames weigh nothing.
TorsoTracker::Measurement TorsoTracker::measure(const std::vector<Segment>& segs, int first, int second, double stamp,
                                                TorsoEstimate& est)
{
  areas_scratch_.clear();
  for (const auto& e : window_)
    if (e.confidence > 0.0)
      areas_scratch_.push_back(e.area);
  const Segment& largest = segs[static_cast<size_t>(first)];
  Measurement m{WindowEntry{stamp, largest.area, 0.0, modelBox(largest)}, 0.0, false};
  m.confidence = areaConfidence(largest.area, areas_scratch_, params_.tolerance, kAreaSigmaFloor);
  m.measured = m.confidence > 0.0;
  if (m.measured)
  {
    m.entry.confidence = m.confidence;
    est.source = "largest";
    est.segment_index = first;
    return m;
  }
  if (second >= 0)
  {
    // 4.4.3.1 / 4.6.2: the torso is often split in two; a passing combination counts half.
    const Segment combined = combineSegments(largest, segs[static_cast<size_t>(second)]);
    const double acc = areaConfidence(combined.area, areas_scratch_, params_.tolerance, kAreaSigmaFloor);
    if (acc > 0.0)
    {
      m = Measurement{WindowEntry{stamp, combined.area, kCombinedScale * acc, modelBox(combined)}, kCombinedScale * acc, true};
      est.source = "combined";
      est.segment_index = -1;
      return m;
    }
  }
  // This frame's box is not trusted (confidence 0): the window's boxes, moved by matching, place it.
  est.segment_index = -1;
  return m;
}

// Appends this frame to the back window; false when the whole window is rejected frames.
bool TorsoTracker::pushWindow(const WindowEntry& entry)
{
  const size_t w = static_cast<size_t>(std::max(1, params_.window_size));
  window_.push_back(entry);
  motion_at_.push_back(motion_);
  while (window_.size() > w)
  {
    window_.pop_front();
    motion_at_.pop_front();
  }
  while (aligned_.size() > w - 1)  // room for this frame's box
    aligned_.pop_front();
  return std::any_of(window_.begin(), window_.end(), [](const WindowEntry& e) { return e.confidence > 0.0; });
}

// Model update, equation 3.7, over the window's boxes each moved by the figure's translation since it was
// observed; then drift correction (4.6.3).
cv::Rect2f TorsoTracker::windowBox(const Contours& contours) const
{
  std::vector<cv::Rect2f> boxes;
  std::vector<double> weights;
  boxes.reserve(window_.size());
  weights.reserve(window_.size());
  for (size_t i = 0; i < window_.size(); ++i)
  {
    const cv::Point2f d = motion_ - motion_at_[i];
    boxes.emplace_back(window_[i].box.x + d.x, window_[i].box.y + d.y, window_[i].box.width, window_[i].box.height);
    weights.push_back(window_[i].confidence);
  }
  const cv::Rect2f aligned = weightedBox(boxes, weights);
  return params_.drift_correction ? driftCorrection(aligned, contours) : aligned;
}

// The window box smoothed by linear regression over the window (4.4.3.2), once three frames are in it.
cv::Rect2f TorsoTracker::smoothedBox(const cv::Rect2f& aligned, double stamp)
{
  aligned_.push_back(aligned);
  if (!params_.regression || aligned_.size() < 3)
    return aligned;
  // window_ and aligned_ end with the same frames (pushed together, both trimmed to w).
  std::vector<double> stamps;
  stamps.reserve(aligned_.size());
  for (size_t i = window_.size() - aligned_.size(); i < window_.size(); ++i)
    stamps.push_back(window_[i].stamp);
  return regressBox(stamps, std::vector<cv::Rect2f>(aligned_.begin(), aligned_.end()), stamp);
}

TorsoEstimate TorsoTracker::update(const Segmentation& segmentation, double stamp)
{
  TorsoEstimate est;
  est.source = "none";
  if (skipFrame(segmentation, stamp, est))
    return est;
  const auto [first, second] = largestTwo(segmentation.segments);
  if (window_.empty())
  {
    TorsoEstimate init = initialise(segmentation, first, stamp);
    init.reset = est.reset;
    return init;
  }
  std::vector<std::vector<cv::Point2f>> fallback;
  const auto& contours = figureContours(segmentation, fallback);
  const MatchStep step = matchFigure(segmentation, contours, est);
  motion_ += cv::Point2f(static_cast<float>(step.shift.x), static_cast<float>(step.shift.y));
  const Measurement m = measure(segmentation.segments, first, second, stamp, est);
  if (!m.measured)
    est.source = step.good ? "matched" : "held";
  if (!pushWindow(m.entry))
  {
    // A whole window of rejected frames: the old evidence is gone, so start again from this frame.
    TorsoEstimate init = initialise(segmentation, first, stamp);
    init.reset = true;
    return init;
  }
  cv::Rect2f out = smoothedBox(windowBox(contours), stamp);
  if (params_.method == TrackerMethod::Improved)
  {
    // The thesis's window mean lags the figure and keeps the union boxes of combined frames; the current
    // frame's body-proportion box is better than it on every sequence of the evaluation set. The thesis's
    // state (window, matching, confidence) still runs: it decides the confidence and the fallbacks.
    int index = -1;
    const cv::Rect2f refined = standingBox(segmentation, &index);
    if (refined.area() > 0.f)
    {
      out = refined;
      est.segment_index = index;
    }
  }
  est.valid = true;
  est.box = out;
  est.confidence = static_cast<float>(std::clamp(frameConfidence(m, step), 0.0, 1.0));
  est.vertices = verticesInBox(contours, out);
  model_vertices_ = templateVertices(contours, out);
  model_box_ = out;
  return est;
}

}  // namespace torso_tracker
