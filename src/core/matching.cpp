// Partial Hausdorff matching (thesis 3.5.3.2, 4.4.3.2; algorithms.md section 3).
#include <torso_tracker/matching.hpp>

#include <opencv2/imgproc.hpp>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <map>
#include <utility>

namespace torso_tracker
{
namespace
{
constexpr float kInf = std::numeric_limits<float>::infinity();
// Coordinates beyond this are treated as invalid (cvRound would overflow long before).
constexpr float kMaxCoord = 1e7f;

bool usable(const cv::Point2f& p)
{
  return std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) < kMaxCoord && std::abs(p.y) < kMaxCoord;
}

// Offsets of the square [-r, r]^2 sorted nearest first, then by (dy, dx): the tie-break order.
const std::vector<cv::Point>& spiralOffsets(int radius)
{
  // Per thread, so that two trackers in two threads never share a cache under construction.
  thread_local std::map<int, std::vector<cv::Point>> cache;
  auto it = cache.find(radius);
  if (it != cache.end())
    return it->second;
  std::vector<cv::Point> offsets;
  offsets.reserve(static_cast<size_t>(2 * radius + 1) * (2 * radius + 1));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      offsets.emplace_back(dx, dy);
  std::sort(offsets.begin(), offsets.end(), [](const cv::Point& a, const cv::Point& b) {
    const int da = a.x * a.x + a.y * a.y, db = b.x * b.x + b.y * b.y;
    if (da != db)
      return da < db;
    if (a.y != b.y)
      return a.y < b.y;
    return a.x < b.x;
  });
  if (cache.size() > 16)  // radii come from parameters; keep the cache bounded
    cache.clear();
  return cache.emplace(radius, std::move(offsets)).first->second;
}

// Distance lookup without the per-call overhead of DistanceMap::at (same semantics).
struct Lookup
{
  const DistanceMap& map;
  cv::Rect roi;
  float operator()(int x, int y) const
  {
    const int c = x - roi.x, r = y - roi.y;
    if (c < 0 || r < 0 || c >= roi.width || r >= roi.height)
      return kInf;
    return map.atRegion(c, r);
  }
};

// Columns of the zero bytes of row[0, n), appended in ascending order.
void zeroColumns(const uchar* row, int n, std::vector<int>& out)
{
  int i = 0;
#ifdef __SSE2__
  const __m128i zero = _mm_setzero_si128();
  for (; i + 16 <= n; i += 16)
  {
    unsigned bits = static_cast<unsigned>(
        _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + i)), zero)));
    while (bits)
    {
      out.push_back(i + __builtin_ctz(bits));
      bits &= bits - 1;
    }
  }
#endif
  for (; i < n; ++i)
    if (row[i] == 0)
      out.push_back(i);
}

// One edge of cv::polylines(img, pts, true, 0, 1, LINE_8) with both ends inside img: OpenCV draws it as
// cv::LineIterator(img, p, q, 8, true) walks it (its Line()), whose steps these are (Bresenham from the left end,
// err = major - 2 minor; on err < 0 a step along the minor axis too). test_distance_map_exact compares them.
void line8(uchar* data, std::size_t step, cv::Point p, cv::Point q)
{
  int dx = q.x - p.x, dy = q.y - p.y;
  if (dx < 0)
  {
    dx = -dx;
    dy = -dy;
    std::swap(p, q);
  }
  const std::ptrdiff_t row = dy < 0 ? -static_cast<std::ptrdiff_t>(step) : static_cast<std::ptrdiff_t>(step);
  dy = std::abs(dy);
  const bool vertical = dy > dx;
  const int major = vertical ? dy : dx, minor = vertical ? dx : dy;
  const std::ptrdiff_t minus_step = vertical ? row : 1, plus_step = vertical ? 1 : row;
  uchar* ptr = data + static_cast<std::size_t>(p.y) * step + static_cast<std::size_t>(p.x);
  int err = major - (minor + minor);
  const int plus_delta = major + major, minus_delta = -(minor + minor);
  for (int i = 0; i <= major; ++i)
  {
    *ptr = 0;
    const int mask = err < 0 ? -1 : 0;
    err += minus_delta + (plus_delta & mask);
    ptr += minus_step + (plus_step & static_cast<std::ptrdiff_t>(mask));
  }
}

// cv::polylines(img, pts, true, cv::Scalar(0), 1, cv::LINE_8): every edge, last to first included, as its
// cv::LineIterator(img, a, b, 8, true) (OpenCV's Line() for a one-pixel LINE_8), without polylines' per-edge
// overhead; an edge with an end outside img is left to cv::LineIterator's clipping.
void drawClosed(cv::Mat& img, const std::vector<cv::Point>& pts)
{
  const cv::Rect inside(0, 0, img.cols, img.rows);
  cv::Point prev = pts.back();
  for (const cv::Point& p : pts)
  {
    if (inside.contains(prev) && inside.contains(p))
      line8(img.data, img.step, prev, p);
    else if ((prev.x < 0 && p.x < 0) || (prev.y < 0 && p.y < 0) || (prev.x >= img.cols && p.x >= img.cols) ||
             (prev.y >= img.rows && p.y >= img.rows))
    {
      // Both ends beyond one side: every pixel of the line is (its coordinates lie between the ends'), so none
      // is drawn (cv::LineIterator's clipLine finds no part inside).
    }
    else
    {
      cv::LineIterator it(img, prev, p, 8, true);
      for (int i = 0; i < it.count; ++i, ++it)
        **it = 0;
    }
    prev = p;
  }
}
}  // namespace

std::size_t hausdorffRank(double fraction, std::size_t n)
{
  if (n == 0)
    return 0;
  if (!(fraction > 0.0))  // also NaN
    return 1;
  // The epsilon keeps e.g. 0.7 * 10 = 7.000000000000001 from becoming 8.
  const double k = std::ceil(std::min(fraction, 1.0) * static_cast<double>(n) - 1e-9);
  return static_cast<std::size_t>(std::clamp(k, 1.0, static_cast<double>(n)));
}

void DistanceMap::build(const std::vector<std::vector<cv::Point2f>>& contours, const cv::Rect& roi)
{
  roi_ = roi;
  if (roi.width <= 0 || roi.height <= 0)
  {
    roi_ = cv::Rect();
    edges_ = cv::Mat();
    dist_ = cv::Mat();
    return;
  }
  // Views into kept buffers: no allocation once the largest ROI has been seen, released after a run of much
  // smaller ROIs (work_buffers.hpp).
  if (shrink_.release(bufferBytes(), 5 * static_cast<std::size_t>(roi.area())))
  {
    edges_buf_.release();
    dist_buf_.release();
  }
  if (edges_buf_.rows < roi.height || edges_buf_.cols < roi.width)
  {
    const int rows = std::max(edges_buf_.rows, roi.height), cols = std::max(edges_buf_.cols, roi.width);
    edges_buf_.create(rows, cols, CV_8UC1);
    dist_buf_.create(rows, cols, CV_32FC1);
  }
  const cv::Rect view(0, 0, roi.width, roi.height);
  edges_ = edges_buf_(view);
  dist_ = dist_buf_(view);
  for (int r = 0; r < roi.height; ++r)  // edges_.setTo(255), row by row (a view: no cv::Mat::setTo set-up)
    std::memset(edges_.ptr<uchar>(r), 255, static_cast<size_t>(roi.width));

  // Edge pixels are 0: cv::distanceTransform measures the distance to the nearest zero pixel.
  for (const auto& contour : contours)
  {
    scratch_.clear();
    for (const auto& p : contour)
      if (usable(p))
        scratch_.emplace_back(cvRound(p.x) - roi.x, cvRound(p.y) - roi.y);
    if (scratch_.size() == 1)
    {
      const cv::Point& q = scratch_[0];
      if (q.x >= 0 && q.y >= 0 && q.x < roi.width && q.y < roi.height)
        edges_.at<uchar>(q) = 0;
    }
    else if (scratch_.size() > 1)
      drawClosed(edges_, scratch_);  // cv::polylines(edges_, scratch_, true, 0, 1, LINE_8)
  }
  // The contour pixels row by row (cv::distanceTransform's zero pixels). Every distance is computed when first
  // read (NaN until then): the exact squared distance to the nearest of them, whose float square root is what
  // cv::distanceTransform's DIST_MASK_PRECISE (Felzenszwalb's lower envelope, exact on these integer squares)
  // gives; test_matching compares the two on random contours.
  row_start_.assign(static_cast<size_t>(roi.height) + 1, 0);
  edge_cols_.clear();
  for (int r = 0; r < roi.height; ++r)
  {
    zeroColumns(edges_.ptr<uchar>(r), roi.width, edge_cols_);
    row_start_[static_cast<size_t>(r) + 1] = static_cast<int>(edge_cols_.size());
  }
  no_edges_ = edge_cols_.empty();
  // No contour in the region: every distance is unknown, i.e. a miss.
  const float unknown = no_edges_ ? kInf : std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < roi.height; ++r)
    std::fill(dist_.ptr<float>(r), dist_.ptr<float>(r) + roi.width, unknown);
}

float DistanceMap::nearest(int c, int r) const
{
  if (no_edges_)
    return kInf;
  long best = std::numeric_limits<long>::max();
  const int rows = roi_.height;
  const auto scan = [&](int row, long dy2) {
    const int* begin = edge_cols_.data() + row_start_[static_cast<size_t>(row)];
    const int* end = edge_cols_.data() + row_start_[static_cast<size_t>(row) + 1];
    if (begin == end)
      return;
    const int* it = std::lower_bound(begin, end, c);
    if (it != end)
      best = std::min(best, static_cast<long>(*it - c) * (*it - c) + dy2);
    if (it != begin)
      best = std::min(best, static_cast<long>(c - it[-1]) * (c - it[-1]) + dy2);
  };
  for (int dy = 0; dy < rows; ++dy)
  {
    const long dy2 = static_cast<long>(dy) * dy;
    if (dy2 >= best)
      break;
    const bool up = r - dy >= 0, down = r + dy < rows;
    if (!up && !down)
      break;
    if (up)
      scan(r - dy, dy2);
    if (down && dy > 0)
      scan(r + dy, dy2);
  }
  return std::sqrt(static_cast<float>(best));
}

const cv::Mat& DistanceMap::distances() const
{
  for (int r = 0; r < dist_.rows; ++r)
    for (int c = 0; c < dist_.cols; ++c)
      atRegion(c, r);
  return dist_;
}

float DistanceMap::at(int x, int y) const
{
  if (dist_.empty())
    return kInf;
  return Lookup{*this, roi_}(x, y);
}

double partialHausdorff(const DistanceMap& map, const std::vector<cv::Point2f>& model, cv::Point shift,
                        double fraction)
{
  // Equation 3.10: the K-th ranked distance of the shifted model points to the current contour.
  if (model.empty() || map.empty())
    return std::numeric_limits<double>::infinity();
  const Lookup lookup{map, map.roi()};
  std::vector<float> values;
  values.reserve(model.size());
  for (const auto& p : model)
    values.push_back(usable(p) ? lookup(cvRound(p.x) + shift.x, cvRound(p.y) + shift.y) : kInf);
  const std::size_t k = hausdorffRank(fraction, model.size());
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k - 1), values.end());
  return values[k - 1];
}

namespace
{
// One translation search: the model's usable points in pixels, the rank K and the best distance so far.
struct TranslationSearch
{
  const Lookup lookup;
  const std::vector<cv::Point>& points;
  std::vector<float>& values;
  const std::size_t k;
  const long max_misses;  ///< n - K: more points above the best and a translation cannot win
  const long unusable;    ///< non-finite model points are misses at every translation
  MatchResult& result;
  float best = kInf;

  // Scores translation s against the best so far; false when rejected early (it cannot beat `best`).
  bool evaluate(const cv::Point& s, float& d)
  {
    values.clear();
    long misses = unusable;
    for (const cv::Point& p : points)
    {
      const float v = lookup(p.x + s.x, p.y + s.y);
      if (v > best)
      {
        // More than n - K points above the best: the K-th value exceeds it, so this cannot win.
        if (++misses > max_misses)
        {
          ++result.rejected;
          return false;
        }
      }
      else
        values.push_back(v);
    }
    ++result.evaluated;
    // Not rejected: at least K values are <= best, and every miss is larger, so the K-th is among them.
    std::nth_element(values.begin(), values.begin() + static_cast<long>(k - 1), values.end());
    d = values[k - 1];
    return true;
  }
};

// The model's usable points rounded to pixels; returns how many were not usable.
long usablePoints(const std::vector<cv::Point2f>& model, std::vector<cv::Point>& points)
{
  points.clear();
  long unusable = 0;
  for (const auto& p : model)
  {
    if (usable(p))
      points.emplace_back(cvRound(p.x), cvRound(p.y));
    else
      ++unusable;
  }
  return unusable;
}

// Translations nearest `predicted` first; with early_accept the first within accept_distance ends it.
cv::Point spiralSearch(TranslationSearch& search, const std::vector<cv::Point>& offsets, cv::Point predicted,
                       double accept_distance, bool early_accept)
{
  cv::Point best_shift = predicted;
  for (const cv::Point& offset : offsets)
  {
    const cv::Point s = predicted + offset;
    float d;
    if (!search.evaluate(s, d))
      continue;
    if (d < search.best)  // strict: an earlier (nearer, then smaller (y, x)) candidate keeps a tie
    {
      search.best = d;
      best_shift = s;
    }
    if (early_accept && search.best <= accept_distance)
    {
      search.result.early_accepted = true;
      break;
    }
  }
  return best_shift;
}

// An accepted match is the first within accept_distance, so it sits on the side of the true shift nearer the
// prediction; descend over the 5x5 neighbourhood (inside the window) to remove that bias. 5x5 rather than
// 3x3: the distance is often flat over one pixel (a side 1 px off either way).
cv::Point polish(TranslationSearch& search, const std::vector<cv::Point>& offsets, cv::Point predicted, int r,
                 cv::Point best_shift)
{
  const size_t neighbours = std::min<size_t>(25, offsets.size());  // offsets[1..24]: the 5x5 square
  bool moved = true;
  while (moved && search.best > 0.f)
  {
    moved = false;
    const cv::Point from = best_shift;
    for (size_t i = 1; i < neighbours; ++i)
    {
      const cv::Point s = from + offsets[i];
      if (std::abs(s.x - predicted.x) > r || std::abs(s.y - predicted.y) > r)
        continue;
      float d;
      if (search.evaluate(s, d) && d < search.best)
      {
        search.best = d;
        best_shift = s;
        moved = true;
      }
    }
  }
  return best_shift;
}
}  // namespace

MatchResult searchTranslation(const DistanceMap& map, const std::vector<cv::Point2f>& model, cv::Point predicted,
                              int radius, double fraction, double accept_distance, bool early_accept)
{
  MatchResult result;
  result.shift = predicted;
  if (model.empty() || map.empty())
    return result;

  thread_local std::vector<cv::Point> points;
  thread_local std::vector<float> values;
  const long unusable = usablePoints(model, points);
  const std::size_t n = model.size();
  const std::size_t k = hausdorffRank(fraction, n);
  const long max_misses = static_cast<long>(n - k);
  if (unusable > max_misses)
  {
    result.distance = std::numeric_limits<double>::infinity();
    return result;
  }
  values.reserve(points.size());
  TranslationSearch search{Lookup{map, map.roi()}, points, values, k, max_misses, unusable, result};

  const int r = std::max(0, radius);
  const std::vector<cv::Point>& offsets = spiralOffsets(r);
  cv::Point best_shift = spiralSearch(search, offsets, predicted, accept_distance, early_accept);
  if (result.early_accepted)
    best_shift = polish(search, offsets, predicted, r, best_shift);

  result.shift = best_shift;
  result.distance = search.best;
  return result;
}

}  // namespace torso_tracker
