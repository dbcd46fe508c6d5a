#include <torso_tracker/torso_carving.hpp>
#include <torso_tracker/inscribed_ball.hpp>
#include <torso_tracker/outer_contour.hpp>
#include <torso_tracker/work_buffers.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

namespace torso_tracker
{
namespace
{
// A piece beside the box sticking out less than kMinArmWidth of the torso segment's ball radius is the rounding of
// the torso's flanks. A strip of the carving box's inset (~0.2 r) is cut off as an arm: on the generator's figures
// it is more often an arm against the body than the torso's flank (training seeds 1-3, clean, 0.3 -> 0.2: arm IoU
// 0.536 -> 0.556, torso 0.683 -> 0.690, label accuracy 0.847 -> 0.851, walk_towards torso isolated 92 -> 100 %,
// tharp torso -0.004; 0 to 0.2 score the same).
constexpr double kMinArmWidth = 0.2;
// The torso's own columns are narrower than the box, whose sides are read from the silhouette's rows (an arm
// against the body widens them), and the pelvis reaches below it: the cut runs kInset of the box's width
// inside each side and kPelvis of its height below it (chosen on training seeds 1-3 of the generator: 0.1 of a
// 0.18-0.49 box; 0.133 of the 0.18-0.48 one ends the cut at the same 0.52 of the figure height, and of the 0.175-0.48
// one at 0.52 too).
constexpr float kInset = 0.1f;
constexpr float kPelvis = 0.133f;
constexpr double kOutlineTolerance = 0.5;  // px: a piece's outline simplified from its pixel contour
// A head with raised arms joined to it is wide; the head itself lies over the central columns of the torso.
constexpr float kWideHead = 0.7f;
constexpr float kHeadColumns = 0.6f;
// A second "head" whose centroid lies beside the central kOtherHeadColumns of the box's columns is a raised forearm
// (training seeds 1-3, clean: tharp head IoU 0.567 -> 0.617; 0.6 gives 0.584, every "head" but the thickest 0.616
// but hop_turn 0.811 -> 0.719: its head comes in two pieces, the neck above the box and the head).
constexpr float kOtherHeadColumns = 0.3f;

cv::Rect2f carvingBox(const cv::Rect2f& b)
{
  return {b.x + kInset * b.width, b.y, (1.f - 2.f * kInset) * b.width, (1.f + kPelvis) * b.height};
}

// Where a leg segment's pixels are the torso's: the box's full width (a wedge reaches the hips' flanks), as deep
// as the cut (training seeds 1-3: deeper takes squatting thighs, 0.15 costs squat 14 points of torso isolated).
cv::Rect2f pelvisBox(const cv::Rect2f& b)
{
  return {b.x, b.y, b.width, (1.f + kPelvis) * b.height};
}

enum Side : uint8_t
{
  kInside = 1,
  kAbove,
  kBelow,
  kLeft,
  kRight
};

// Pixel (x, y) covers the point (x, y), as cv::fillPoly and the evaluation rasterise.
Side sideOf(float x, float y, const cv::Rect2f& b)
{
  if (y < b.y)
    return kAbove;
  if (y >= b.y + b.height)
    return kBelow;
  if (x < b.x)
    return kLeft;
  if (x >= b.x + b.width)
    return kRight;
  return kInside;
}

float imageColumn(int x, int)
{
  return static_cast<float>(x);
}

// The image turned by -lean about pivot: the frame of a leaning body's box (leaningTorsoBox).
struct BodyFrame
{
  cv::Point2f pivot;
  float cos_a = 1.f, sin_a = 0.f;
  cv::Point2f operator()(const cv::Point2f& p) const
  {
    const cv::Point2f d = p - pivot;
    return {pivot.x + cos_a * d.x + sin_a * d.y, pivot.y - sin_a * d.x + cos_a * d.y};
  }
};

// A piece below the box whose centroid is beside the box's columns is a hand hanging beside the thighs.
const char* partOf(Side s, const cv::Point2f& centroid, const cv::Rect2f& box)
{
  if (s == kBelow && (centroid.x < box.x || centroid.x > box.br().x))
    return "arm";
  switch (s)
  {
    case kAbove:
      return "head";
    case kBelow:
      return "leg";
    case kLeft:
    case kRight:
      return "arm";
    default:
      return "";
  }
}

struct Piece
{
  cv::Mat mask;  ///< CV_8U over `at`, 255 inside
  Side side;
  cv::Rect at;  ///< in the region of interest: the piece's bounds with a margin (withMargin)
  cv::Moments moments;  ///< of the mask, as cv::moments(mask, true)
};

cv::Rect2f pointBounds(const std::vector<cv::Point2f>& pts)
{
  float x0 = pts[0].x, y0 = pts[0].y, x1 = x0, y1 = y0;
  for (const cv::Point2f& p : pts)
  {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

// The pixels over bounds b, with a margin: where an outline inside b is rasterised.
cv::Rect pixelRoi(const cv::Rect2f& b)
{
  return cv::Rect(cv::Point(static_cast<int>(std::floor(b.x)) - 1, static_cast<int>(std::floor(b.y)) - 1),
                  cv::Point(static_cast<int>(std::ceil(b.br().x)) + 2, static_cast<int>(std::ceil(b.br().y)) + 2));
}

// The rectangle of bounds with a one-pixel margin, inside an image of `size`: where a piece's mask is cut out.
cv::Rect withMargin(const cv::Rect& bounds, const cv::Size& size)
{
  return (bounds + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect(cv::Point(), size);
}

// Fills `outline` (image pixels) with 255 into img, whose pixel (0, 0) is image pixel `origin`.
void fillOutline(cv::Mat& img, const std::vector<cv::Point2f>& outline, const cv::Point& origin)
{
  std::vector<cv::Point> pts;
  pts.reserve(outline.size());
  for (const cv::Point2f& p : outline)
    pts.emplace_back(cvRound((p.x - static_cast<float>(origin.x)) * 16.f), cvRound((p.y - static_cast<float>(origin.y)) * 16.f));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8, 4);
}

// Per-thread images of one cut (its side image and its pieces' masks): views into kept buffers, valid until the
// next cut; what is kept past a cut is bounded (done(), issue 19).
struct CutImages
{
  std::vector<cv::Mat> buffers;
  size_t used = 0;
  cv::Mat zeros(const cv::Size& size)
  {
    if (used == buffers.size())
      buffers.emplace_back();
    cv::Mat& b = buffers[used++];
    if (b.rows < size.height || b.cols < size.width)
      b.create(std::max(b.rows, size.height), std::max(b.cols, size.width), CV_8UC1);
    cv::Mat view = b(cv::Rect(cv::Point(), size));
    view.setTo(0);
    return view;
  }
  void done()
  {
    // At most a quarter of kKeepBytes in all (a figure of 1280x960 cuts in well under that): a huge frame cuts
    // many pieces just under the limit each, on threads that may get no further frame.
    size_t kept = 0;
    for (cv::Mat& b : buffers)
    {
      kept += b.total();
      if (kept > BufferShrinkPolicy::kKeepBytes / 4)
        b.release();
    }
    used = 0;
  }
};

// A per-thread vector is not kept above kKeepBytes past its use (issue 19: the thread may get no further frame).
template <typename T>
void trimKept(std::vector<T>& v)
{
  if (v.capacity() * sizeof(T) > BufferShrinkPolicy::kKeepBytes)
    std::vector<T>().swap(v);
}
thread_local CutImages cut_images;

// Marks each non-zero pixel of img (whose pixel (0, 0) is image pixel `at`) with side(x, y).
template <typename SideFn>
void markSides(cv::Mat& img, const cv::Point& at, SideFn side)
{
  for (int y = 0; y < img.rows; ++y)
  {
    uint8_t* row = img.ptr<uint8_t>(y);
    for (int x = 0; x < img.cols; ++x)
      if (row[x])
        row[x] = side(x + at.x, y + at.y);
  }
}

// sideOf an upright box for every pixel.
struct BoxSides
{
  cv::Rect2f box;
  Side operator()(int x, int y) const { return sideOf(static_cast<float>(x), static_cast<float>(y), box); }
};

// The first column x with static_cast<float>(x) >= t (exact: image columns are far below 2^24), as an offset
// from `origin` clamped to [0, cols].
int firstColumnFrom(float t, int origin, int cols)
{
  const double c = std::ceil(std::clamp(static_cast<double>(t), -1e9, 1e9)) - origin;
  return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cols)));
}

// markSides for a box a row at a time: a row above or below it has one side, one beside it three column ranges.
void markSides(cv::Mat& img, const cv::Point& at, const BoxSides& sides)
{
  const cv::Rect2f& b = sides.box;
  const float bottom = b.y + b.height;
  const int left_end = firstColumnFrom(b.x, at.x, img.cols);
  const int right_begin = std::max(left_end, firstColumnFrom(b.x + b.width, at.x, img.cols));
  const auto mark = [](uint8_t* row, int x0, int x1, uint8_t v) {
    for (int x = x0; x < x1; ++x)
      row[x] = row[x] ? v : 0;  // no branch: the loop vectorises
  };
  for (int y = 0; y < img.rows; ++y)
  {
    uint8_t* row = img.ptr<uint8_t>(y);
    const float fy = static_cast<float>(y + at.y);
    if (fy < b.y || fy >= bottom)
    {
      mark(row, 0, img.cols, fy < b.y ? kAbove : kBelow);
      continue;
    }
    mark(row, 0, left_end, kLeft);
    mark(row, left_end, right_begin, kInside);
    mark(row, right_begin, img.cols, kRight);
  }
}

// The segment's pixels, each marked with side(x, y), over roi (the outline's bounds plus a margin).
template <typename SideFn>
cv::Mat sideImage(const std::vector<cv::Point2f>& outline, SideFn side, cv::Rect* roi)
{
  *roi = pixelRoi(pointBounds(outline));
  cv::Mat img = cut_images.zeros(roi->size());
  fillOutline(img, outline, roi->tl());
  markSides(img, roi->tl(), side);
  return img;
}

// A component's raw moments up to the second order without m11, summed from its runs in exact integers:
// cv::moments of a binary mask sums integers too, so moments() equals it bit for bit (its central moments
// come from the same cv::Moments formulas) without another pass over the pixels.
struct RunSums
{
  int64_t n = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  void add(int y, int x0, int x1)
  {
    const int64_t len = x1 - x0 + 1, a = x0, b = x1;
    n += len;
    sx += (a + b) * len / 2;
    sxx += (b * (b + 1) * (2 * b + 1) - (a - 1) * a * (2 * a - 1)) / 6;
    sy += len * y;
    syy += len * y * y;
  }
  /// cv::moments(mask, true) of these pixels in a mask whose pixel (0, 0) is `origin` (m11 and the third
  /// order, which the carving does not read, are 0).
  cv::Moments moments(const cv::Point& origin) const
  {
    const int64_t ox = origin.x, oy = origin.y;
    const int64_t m10 = sx - ox * n, m01 = sy - oy * n;
    const int64_t m20 = sxx - 2 * ox * sx + ox * ox * n, m02 = syy - 2 * oy * sy + oy * oy * n;
    return cv::Moments(static_cast<double>(n), static_cast<double>(m10), static_cast<double>(m01),
                       static_cast<double>(m20), 0.0, static_cast<double>(m02), 0.0, 0.0, 0.0, 0.0);
  }
};

struct Component
{
  int area = 0;
  int x0 = 0, x1 = 0;  ///< columns it spans, inclusive
  uint8_t value = 0;
  int y0 = 0, y1 = 0;  ///< rows it spans, inclusive
  RunSums sums;
  int first_run = -1, last_run = -1;  ///< into Labelling::runs, linked by LabelRun::next
  cv::Rect bounds() const { return {x0, y0, x1 - x0 + 1, y1 - y0 + 1}; }
};

// A maximal run of equal value of a row, columns x0..x1; next: the next run of its component (-1 after the last).
struct LabelRun
{
  int y, x0, x1;
  uint8_t value;
  int parent, next;
};

// Components with their runs, instead of a label image: a piece's mask and the dropped pieces are written from
// the runs (a piece's pixels only, not a compare of every pixel of its bounds). Kept per thread: no allocation.
struct Labelling
{
  std::vector<Component> comp;  ///< index 0 unused
  std::vector<LabelRun> runs;
  std::vector<int> label_of;  ///< per run: its component while labelling (roots only)
  void trim()
  {
    trimKept(comp);
    trimKept(runs);
    trimKept(label_of);
  }
  /// Sets component k's pixels of img (whose pixel (0, 0) is image pixel origin) to v.
  void fill(int k, cv::Mat& img, const cv::Point& origin, uint8_t v) const
  {
    for (int r = comp[static_cast<size_t>(k)].first_run; r >= 0; r = runs[static_cast<size_t>(r)].next)
    {
      const LabelRun& run = runs[static_cast<size_t>(r)];
      uint8_t* row = img.ptr<uint8_t>(run.y - origin.y) - origin.x;
      std::fill(row + run.x0, row + run.x1 + 1, v);
    }
  }
};

// The end (exclusive) of the run of value v from column x of a row of `cols` bytes, eight bytes a step (the first
// byte that differs is the lowest non-zero byte of the XOR on a little-endian machine).
int runEnd(const uint8_t* row, int x, int cols, uint8_t v)
{
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "runEnd reads bytes as a little-endian word");
  const uint64_t pattern = 0x0101010101010101ull * v;
  for (; x + 8 <= cols; x += 8)
  {
    uint64_t w;
    std::memcpy(&w, row + x, sizeof w);
    if (w != pattern)
      return x + __builtin_ctzll(w ^ pattern) / 8;
  }
  while (x < cols && row[x] == v)
    ++x;
  return x;
}

// Numbers the union-find roots in raster order and sums each component from its runs, linking them.
void gather(Labelling& out)
{
  out.comp.assign(1, Component());
  out.label_of.assign(out.runs.size(), 0);
  for (size_t r = 0; r < out.runs.size(); ++r)
  {
    LabelRun& run = out.runs[r];
    int root = static_cast<int>(r);
    while (out.runs[static_cast<size_t>(root)].parent != root)
      root = out.runs[static_cast<size_t>(root)].parent;
    if (root == static_cast<int>(r))
    {
      out.label_of[r] = static_cast<int>(out.comp.size());
      out.comp.push_back(Component{0, run.x0, run.x1, run.value, run.y, run.y, RunSums(), static_cast<int>(r), -1});
    }
    Component& c = out.comp[static_cast<size_t>(out.label_of[static_cast<size_t>(root)])];
    c.area += run.x1 - run.x0 + 1;
    c.x0 = std::min(c.x0, run.x0);
    c.x1 = std::max(c.x1, run.x1);
    c.y1 = run.y;  // runs come in raster order
    c.sums.add(run.y, run.x0, run.x1);
    if (c.last_run >= 0)
      out.runs[static_cast<size_t>(c.last_run)].next = static_cast<int>(r);
    c.last_run = static_cast<int>(r);
  }
}

// 8-connected components of the pixels of `img` of equal value, of `only` (or, when `only` is 0, of every value
// but 0 and kInside) into out: component k >= 1 is the k-th in raster order of its first pixel, with its area,
// columns, value and runs. Written here because OpenCV's connectedComponents hands a region this small to its
// thread pool, which costs more than the labelling. Runs of a row are joined to the touching runs of equal value
// of the row above (union-find, the earliest run the root); one pass serves all four sides outside the box.
void components(const cv::Mat& img, uint8_t only, Labelling& out)
{
  std::vector<LabelRun>& runs = out.runs;
  runs.clear();
  const auto find = [&runs](int r) {
    while (runs[r].parent != r)
      r = runs[r].parent = runs[runs[r].parent].parent;
    return r;
  };
  size_t above_begin = 0, above_end = 0;
  for (int y = 0; y < img.rows; ++y)
  {
    const uint8_t* row = img.ptr<uint8_t>(y);
    const size_t begin = runs.size();
    for (int x0 = 0, x; x0 < img.cols; x0 = x + 1)
    {
      const uint8_t v = row[x0];
      x = runEnd(row, x0, img.cols, v) - 1;  // the run is x0..x; a skipped value is skipped run by run too
      if (!v || (only ? v != only : v == kInside))
        continue;
      const int r = static_cast<int>(runs.size());
      runs.push_back(LabelRun{y, x0, x, v, r, -1});
      for (size_t q = above_begin; q < above_end; ++q)
        if (runs[q].value == v && runs[q].x0 <= x + 1 && runs[q].x1 >= x0 - 1)
        {
          const int a = find(static_cast<int>(q)), b = find(r);
          runs[static_cast<size_t>(std::max(a, b))].parent = std::min(a, b);
        }
    }
    above_begin = begin;
    above_end = runs.size();
  }
  gather(out);
}

// How far a piece sticks out across the body: the span of across(x, y) over component k's pixels (image columns
// for an upright body; `at` is the image pixel of labelled pixel (0, 0)). across is monotonic along a row (a
// rotation's x, rounded monotonically), so a run's extremes are at its ends.
template <typename AcrossFn>
float acrossSpan(const Labelling& l, int k, const cv::Point& at, AcrossFn across)
{
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (int r = l.comp[static_cast<size_t>(k)].first_run; r >= 0; r = l.runs[static_cast<size_t>(r)].next)
  {
    const LabelRun& run = l.runs[static_cast<size_t>(r)];
    const float a = across(run.x0 + at.x, run.y + at.y), b = across(run.x1 + at.x, run.y + at.y);
    lo = std::min({lo, a, b});
    hi = std::max({hi, a, b});
  }
  return hi >= lo ? hi - lo + 1.f : 0.f;
}

// Component k as a piece on `side`: its mask (255 on its pixels) over its bounds with a margin in the
// labelled image of `size`.
Piece pieceOf(const Labelling& l, int k, Side side, const cv::Size& size)
{
  const Component& c = l.comp[static_cast<size_t>(k)];
  const cv::Rect sub = withMargin(c.bounds(), size);
  cv::Mat mask = cut_images.zeros(sub.size());
  l.fill(k, mask, sub.tl(), 255);
  return Piece{mask, side, sub, c.sums.moments(sub.tl())};
}

// The connected pieces outside the box of at least min_px pixels; smaller ones are marked inside again, and
// so are pieces beside it that stick out less than min_side px: the rounding of the torso's flanks, not an arm.
// Pieces come side by side (above, below, left, right), each side's in raster order.
template <typename AcrossFn>
std::vector<Piece> outsidePieces(cv::Mat& sides, const cv::Point& at, int min_px, int min_side, AcrossFn across)
{
  std::vector<Piece> out;
  thread_local Labelling l;
  components(sides, 0, l);
  for (const Side s : {kAbove, kBelow, kLeft, kRight})
    for (int k = 1; k < static_cast<int>(l.comp.size()); ++k)
    {
      if (l.comp[static_cast<size_t>(k)].value != s)
        continue;
      const bool beside = s == kLeft || s == kRight;
      if (l.comp[static_cast<size_t>(k)].area >= min_px &&
          (!beside || acrossSpan(l, k, at, across) >= static_cast<float>(min_side)))
        out.push_back(pieceOf(l, k, s, sides.size()));
      else
        l.fill(k, sides, cv::Point(), kInside);  // components do not overlap: the others are not changed
    }
  l.trim();
  return out;
}

// The pixel outline of the piece in `mask`: traced when it is one component (a label's pixels), else the longest
// of findContours'. Points into per-thread buffers, valid until the next call; null when the mask is empty.
const std::vector<cv::Point>* pieceContour(const cv::Mat& mask, bool one_component)
{
  thread_local std::vector<cv::Point> traced;
  thread_local std::vector<std::vector<cv::Point>> contours;
  if (one_component && outerContour(mask, traced))
    return &traced;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);  // reads a bordered copy
  if (contours.empty())
    return nullptr;
  return &*std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
}

// A segment of a piece: outline, pixel area, centroid, moments rectangle and maximal inscribed ball. `mask` is
// the piece over its bounds with a margin (withMargin), whose pixel (0, 0) is image pixel `offset`; m its moments;
// one_component: the mask is one label's pixels.
Segment segmentOf(const cv::Mat& mask, const cv::Point& offset, const cv::Moments& m, bool one_component)
{
  Segment s;
  if (mask.empty())
    return s;
  const std::vector<cv::Point>* c = pieceContour(mask, one_component);
  if (!c)
    return s;
  thread_local std::vector<cv::Point> simple;
  cv::approxPolyDP(*c, simple, kOutlineTolerance, true);  // the pixel staircase is not the shape
  s.outline.reserve(simple.size() >= 3 ? simple.size() : c->size());
  for (const cv::Point& p : simple.size() >= 3 ? simple : *c)
    s.outline.emplace_back(static_cast<float>(p.x + offset.x), static_cast<float>(p.y + offset.y));
  s.area = m.m00;
  const cv::Point2f g(static_cast<float>(m.m10 / m.m00), static_cast<float>(m.m01 / m.m00));
  s.centroid = g + cv::Point2f(offset);
  // Equivalent rectangle: a uniform rectangle of side a has sigma a / sqrt(12), so half-side sqrt(3) sigma.
  const float hx = static_cast<float>(std::sqrt(3.0 * m.mu20 / m.m00)), hy = static_cast<float>(std::sqrt(3.0 * m.mu02 / m.m00));
  s.core_box = cv::Rect2f(s.centroid.x - hx, s.centroid.y - hy, 2.f * hx, 2.f * hy);
  s.box = pointBounds(s.outline);
  const InscribedBall ball = inscribedBall(mask);  // cv::distanceTransform's maximum, without its image
  s.ball_center = cv::Point2f(ball.at + offset);
  s.ball_radius = ball.radius;
  return s;
}

// The link of a piece to the torso: the piece's side of its bounds that faces the box.
SegmentLink linkTo(int torso, int piece, const Segment& s, Side side)
{
  const cv::Rect2f& b = s.box;
  SegmentLink l;
  l.a = std::min(torso, piece);
  l.b = std::max(torso, piece);
  switch (side)
  {
    case kAbove:
      l.p = {b.x, b.br().y}, l.q = b.br();
      break;
    case kBelow:
      l.p = b.tl(), l.q = {b.br().x, b.y};
      break;
    case kLeft:
      l.p = {b.br().x, b.y}, l.q = b.br();
      break;
    default:
      l.p = b.tl(), l.q = {b.x, b.br().y};
  }
  l.length = static_cast<float>(cv::norm(l.p - l.q));
  return l;
}

// A segment cut in pieces: the kept piece first, then the others with the side they lie on.
struct Cut
{
  std::vector<Segment> segments;
  std::vector<Side> sides;
};

// Cuts `segment` by side(x, y): pieces off kInside of at least min_px pixels (beside: min_side px wide) are
// cut off, the largest inside piece is kept, other inside pieces of min_px are unlabelled pieces. Empty when
// nothing is cut.
template <typename SideFn, typename AcrossFn>
Cut cutSegment(const Segment& segment, SideFn side, AcrossFn across, int min_px, int min_side)
{
  struct Done
  {
    ~Done() { cut_images.done(); }  // after the cut's images are gone
  } done;
  thread_local Labelling inside;
  struct Trim
  {
    Labelling& l;
    ~Trim() { l.trim(); }
  } trim{inside};
  cv::Rect roi;
  cv::Mat sides = sideImage(segment.outline, side, &roi);
  std::vector<Piece> pieces = outsidePieces(sides, roi.tl(), min_px, min_side, across);
  inside.comp.clear();
  if (!pieces.empty())
    components(sides, kInside, inside);
  const std::vector<Component>& comp = inside.comp;
  const int k = static_cast<int>(comp.size());
  if (k < 2)
    return {};  // nothing cut off, or nothing left inside
  int main = 1;
  for (int i = 2; i < k; ++i)
    if (comp[i].area > comp[main].area)
      main = i;
  for (int i = 1; i < k; ++i)
    if (i != main && comp[i].area >= min_px)
      pieces.push_back(pieceOf(inside, i, kInside, sides.size()));  // cut off from the kept piece by the others
  Cut cut;
  const Piece kept = pieceOf(inside, main, kInside, sides.size());
  cut.segments.push_back(segmentOf(kept.mask, roi.tl() + kept.at.tl(), kept.moments, true));
  cut.segments.back().label = segment.label;
  cut.sides.push_back(kInside);
  for (const Piece& p : pieces)
  {
    cut.segments.push_back(segmentOf(p.mask, roi.tl() + p.at.tl(), p.moments, true));
    cut.sides.push_back(p.side);
  }
  // The contour samples go to the piece that covers them, the rest stay with the kept piece.
  for (const cv::Point2f& q : segment.samples)
  {
    const cv::Point at(cvRound(q.x) - roi.x, cvRound(q.y) - roi.y);
    size_t owner = 0;
    for (size_t j = 0; j < pieces.size(); ++j)
      if (at.inside(pieces[j].at) && pieces[j].mask.at<uint8_t>(at - pieces[j].at.tl()))
        owner = j + 1;
    cut.segments[owner].samples.push_back(q);
  }
  return cut;
}

// segments[index] replaced by the cut's kept piece, the others appended, all sorted by area again; links
// renumbered and one added from each piece off kInside to the kept piece. *tracked (an index into the input)
// is renumbered too.
void splice(Segmentation& seg, int index, Cut cut, int* tracked)
{
  std::vector<Segment> all = std::move(seg.segments);
  all[static_cast<size_t>(index)] = std::move(cut.segments[0]);
  std::vector<int> slot{index};
  for (size_t j = 1; j < cut.segments.size(); ++j)
  {
    slot.push_back(static_cast<int>(all.size()));
    all.push_back(std::move(cut.segments[j]));
  }
  std::vector<int> order(all.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return all[a].area > all[b].area; });
  std::vector<int> rank(all.size());
  seg.segments.clear();
  for (size_t r = 0; r < order.size(); ++r)
  {
    rank[static_cast<size_t>(order[r])] = static_cast<int>(r);
    seg.segments.push_back(std::move(all[static_cast<size_t>(order[r])]));
  }
  for (SegmentLink& l : seg.links)
  {
    const int a = rank[static_cast<size_t>(l.a)], b = rank[static_cast<size_t>(l.b)];
    l.a = std::min(a, b);
    l.b = std::max(a, b);
  }
  const int kept = rank[static_cast<size_t>(index)];
  for (size_t j = 1; j < slot.size(); ++j)
    if (cut.sides[j] != kInside)
    {
      const int piece = rank[static_cast<size_t>(slot[j])];
      seg.links.push_back(linkTo(kept, piece, seg.segments[static_cast<size_t>(piece)], cut.sides[j]));
    }
  if (tracked && *tracked >= 0)
    *tracked = rank[static_cast<size_t>(*tracked)];
}

// Raised arms that the flow joined to the head: a head segment above the box at least kWideHead of the box's
// width keeps the central kHeadColumns of the box's columns; what lies beside them is an arm.
void trimRaisedArms(Segmentation& seg, const cv::Rect2f& box, int min_px, int min_side, int* torso_index)
{
  const float x0 = box.x + 0.5f * (1.f - kHeadColumns) * box.width, x1 = x0 + kHeadColumns * box.width;
  auto side = [&](int x, int) { return static_cast<float>(x) < x0 ? kLeft : static_cast<float>(x) >= x1 ? kRight : kInside; };
  // A splice reorders the segments: scan again after each (the kept head is narrower than kWideHead then).
  for (bool cut_one = true; cut_one;)
  {
    cut_one = false;
    for (int i = 0; i < static_cast<int>(seg.segments.size()) && !cut_one; ++i)
    {
      const Segment& s = seg.segments[static_cast<size_t>(i)];
      if (s.label != "head" || s.centroid.y > box.y || s.box.width < kWideHead * box.width || s.outline.size() < 3)
        continue;
      Cut cut = cutSegment(s, side, imageColumn, min_px, min_side);
      for (size_t j = 1; j < cut.segments.size(); ++j)
        cut.segments[j].label = cut.sides[j] == kInside ? "" : "arm";
      cut_one = !cut.segments.empty();
      if (cut_one)
        splice(seg, i, std::move(cut), torso_index);
    }
  }
}

// One head: of the segments labelled so, the thickest is the head; another beside the head's columns of the box
// (across: a centroid's column in the box's frame) is a raised forearm. The torso's cut calls every piece it cuts
// off above the box "head".
template <typename AcrossFn>
void oneHead(Segmentation& seg, const cv::Rect2f& box, AcrossFn across)
{
  int head = -1;
  for (int i = 0; i < static_cast<int>(seg.segments.size()); ++i)
    if (seg.segments[static_cast<size_t>(i)].label == "head" &&
        (head < 0 || seg.segments[static_cast<size_t>(i)].ball_radius > seg.segments[static_cast<size_t>(head)].ball_radius))
      head = i;
  const float x0 = box.x + 0.5f * (1.f - kOtherHeadColumns) * box.width, x1 = x0 + kOtherHeadColumns * box.width;
  for (int i = 0; i < static_cast<int>(seg.segments.size()); ++i)
  {
    Segment& s = seg.segments[static_cast<size_t>(i)];
    const float x = across(s.centroid);
    if (i != head && s.label == "head" && (x < x0 || x >= x1))
      s.label = "arm";
  }
}

// One segment of the pixels of a and b (they touch): a's label, both its samples.
Segment united(const Segment& a, const Segment& b)
{
  const cv::Rect roi = pixelRoi(pointBounds(a.outline) | pointBounds(b.outline));
  cv::Mat mask = cv::Mat::zeros(roi.size(), CV_8U);
  fillOutline(mask, a.outline, roi.tl());
  fillOutline(mask, b.outline, roi.tl());
  const cv::Rect bounds = cv::boundingRect(mask);
  const cv::Rect sub = withMargin(bounds, mask.size());
  Segment out = bounds.area() > 0 ? segmentOf(mask(sub), roi.tl() + sub.tl(), cv::moments(mask(sub), true), false) : Segment();
  out.label = a.label;
  out.samples = a.samples;
  out.samples.insert(out.samples.end(), b.samples.begin(), b.samples.end());
  return out;
}

// What of a `label` segment reaching out of `region` lies in it is the torso's: a leg's wedge of the pelvis (the
// narrowing cut at the crotch runs from the hips' flanks down to it; region pelvisBox), an arm segment whose flow
// boundary ran through the torso's columns (region the carving box). Training seeds 1-3, clean: pelvis pixels
// given to a leg 41 -> 24 % on genie, 39 -> 33 % on tharp; the arms' claim: squat torso isolated 32 -> 39 %.
void claimForTorso(Segmentation& seg, const char* label, const cv::Rect2f& region, int min_px, int* torso_index)
{
  auto side = [&](int x, int y) {
    return sideOf(static_cast<float>(x), static_cast<float>(y), region) == kInside ? kAbove : kInside;
  };
  Segment torso = seg.segments[static_cast<size_t>(*torso_index)];
  bool claimed = false;
  for (int i = 0; i < static_cast<int>(seg.segments.size()); ++i)  // each once: no splice in between
  {
    Segment& s = seg.segments[static_cast<size_t>(i)];
    const cv::Rect2f inside = s.box & region;
    if (i == *torso_index || s.label != label || s.outline.size() < 3 || !(inside.area() > 0.f) || inside == s.box)
      continue;
    Cut cut = cutSegment(s, side, imageColumn, min_px, 1);
    if (cut.segments.size() < 2 ||
        std::any_of(cut.sides.begin() + 1, cut.sides.end(), [](Side d) { return d != kAbove; }))
      continue;  // nothing in the region, or the rest falls apart: leave it as the flow cut it
    for (size_t j = 1; j < cut.segments.size(); ++j)
      torso = united(torso, cut.segments[j]);
    cut.segments[0].label = s.label;
    s = std::move(cut.segments[0]);
    claimed = true;
  }
  if (!claimed)
    return;
  Cut whole;
  whole.segments.push_back(std::move(torso));
  whole.sides.push_back(kInside);
  splice(seg, *torso_index, std::move(whole), torso_index);  // sorted by area again
}
}  // namespace

CarvedTorso carveTorso(const Segmentation& segmentation, int torso_index, const cv::Rect2f& box, double min_fraction,
                       bool labels, float lean, const cv::Point2f& pivot)
{
  CarvedTorso out{segmentation, torso_index};
  const int n = static_cast<int>(segmentation.segments.size());
  if (torso_index < 0 || torso_index >= n || !(box.area() > 0.f) || !std::isfinite(box.x + box.y + box.width + box.height))
    return out;
  const Segment& torso = segmentation.segments[static_cast<size_t>(torso_index)];
  if (torso.outline.size() < 3)
    return out;
  const cv::Rect2f cut_box = carvingBox(box);
  const int min_px = std::max(1, static_cast<int>(std::ceil(min_fraction * segmentation.figure_area)));
  // An arm is about half a torso ball radius wide (thickest ball of the segment; the evaluation's figures).
  const int min_side = std::max(1, static_cast<int>(std::lround(kMinArmWidth * torso.ball_radius)));
  const BodyFrame body{pivot, std::cos(lean), std::sin(lean)};
  auto inBody = [&](int x, int y) { return body(cv::Point2f(static_cast<float>(x), static_cast<float>(y))); };
  Cut cut = lean == 0.f
                ? cutSegment(torso, BoxSides{cut_box}, imageColumn, min_px, min_side)
                : cutSegment(torso, [&](int x, int y) { const cv::Point2f q = inBody(x, y); return sideOf(q.x, q.y, cut_box); },
                             [&](int x, int y) { return inBody(x, y).x; }, min_px, min_side);
  for (size_t j = 1; j < cut.segments.size(); ++j)
    cut.segments[j].label = labels ? partOf(cut.sides[j], lean == 0.f ? cut.segments[j].centroid : body(cut.segments[j].centroid), cut_box) : "";
  if (!cut.segments.empty())
    splice(out.segmentation, torso_index, std::move(cut), &out.torso_index);
  if (!labels)
    return out;
  if (lean == 0.f)
    trimRaisedArms(out.segmentation, box, min_px, min_side, &out.torso_index);
  oneHead(out.segmentation, box, [&](const cv::Point2f& p) { return body(p).x; });  // body: identity when upright
  if (lean == 0.f)
  {
    claimForTorso(out.segmentation, "leg", pelvisBox(box), min_px, &out.torso_index);
    claimForTorso(out.segmentation, "arm", cut_box, min_px, &out.torso_index);
  }
  return out;
}

}  // namespace torso_tracker
