#include <torso_tracker/preprocessing.hpp>

#include <torso_tracker/binary_morphology.hpp>
#include <torso_tracker/fixed_gaussian.hpp>
#include <torso_tracker/outer_contour.hpp>
#include <torso_tracker/work_buffers.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstring>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace torso_tracker
{
namespace
{
cv::Rect grow(const cv::Rect& r, int margin, const cv::Size& bounds)
{
  cv::Rect g(r.x - margin, r.y - margin, r.width + 2 * margin, r.height + 2 * margin);
  return g & cv::Rect(0, 0, bounds.width, bounds.height);
}

// Index of the first non-zero byte of p[0, n), or n.
int firstNonZero(const uchar* p, int n)
{
  int i = 0;
#ifdef __SSE2__
  const __m128i zero = _mm_setzero_si128();
  for (; i + 16 <= n; i += 16)
  {
    const int eq = _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i)), zero));
    if (eq != 0xFFFF)
      return i + __builtin_ctz(~eq & 0xFFFF);
  }
#endif
  for (; i < n; ++i)
    if (p[i])
      return i;
  return n;
}

// Index of the last non-zero byte of p[0, n), or -1.
int lastNonZero(const uchar* p, int n)
{
  int i = n;
#ifdef __SSE2__
  const __m128i zero = _mm_setzero_si128();
  for (; i >= 16; i -= 16)
  {
    const int eq =
        _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i - 16)), zero));
    if (eq != 0xFFFF)
      return i - 16 + 31 - __builtin_clz(~eq & 0xFFFF);
  }
#endif
  for (; i > 0; --i)
    if (p[i - 1])
      return i - 1;
  return -1;
}

// Whether p[0, n) is all zero: 64 bytes a step (OR of four loads), then 16, then bytes.
bool allZero(const uchar* p, int n)
{
  int i = 0;
#ifdef __SSE2__
  const __m128i zero = _mm_setzero_si128();
  const auto at = [p](int k) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + k)); };
  for (; i + 64 <= n; i += 64)
  {
    const __m128i v = _mm_or_si128(_mm_or_si128(at(i), at(i + 16)), _mm_or_si128(at(i + 32), at(i + 48)));
    if (_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero)) != 0xFFFF)
      return false;
  }
  for (; i + 16 <= n; i += 16)
    if (_mm_movemask_epi8(_mm_cmpeq_epi8(at(i), zero)) != 0xFFFF)
      return false;
#endif
  for (; i < n; ++i)
    if (p[i])
      return false;
  return true;
}

// Per-thread work buffers: the ROI changes size every frame, views into these keep the hot path free of
// image allocations once the largest ROI has been seen; after a run of much smaller ROIs they are released.
struct WorkBuffers
{
  cv::Mat a, b;
  cv::Mat band;  ///< gaussianThreshold's mask of the pixels whose window is not uniform
  cv::Mat element;
  int element_size = -1;
  KernelRuns element_runs;  ///< of element; empty when the closing on bits cannot take it
  BitClosing bits;          ///< the closing of a 0/255 silhouette on bits
  BufferShrinkPolicy shrink;
  std::size_t bytes() const
  {
    return a.total() * a.elemSize() + b.total() * b.elemSize() + band.total() * band.elemSize() + bits.bytes();
  }
  void fit(const cv::Size& size)
  {
    if (shrink.release(bytes(), 2 * static_cast<std::size_t>(size.area())))
      release();
  }
  // After the frame: buffers of a huge frame are not kept at all.
  void capAfterFrame()
  {
    if (bytes() > BufferShrinkPolicy::kMaxKeptBytes)
      release();
  }
  void release()
  {
    a.release();
    b.release();
    band.release();
    bits = BitClosing();
  }
  cv::Mat view(cv::Mat& buf, const cv::Size& size)
  {
    if (buf.rows < size.height || buf.cols < size.width)
      buf.create(std::max(buf.rows, size.height), std::max(buf.cols, size.width), CV_8UC1);
    return buf(cv::Rect(0, 0, size.width, size.height));
  }
};

// Thesis 4.4.1.4: sigma >= 1.0 means a corrupted silhouette: close with the W_m square, then smooth.
// Then threshold at t. Works in `roi` only; returns the binary ROI (a view into a per-thread buffer, valid
// until the next call on this thread). BORDER_ISOLATED: the ROI's surroundings are not read, exactly as if
// the ROI had been copied out first.
thread_local WorkBuffers work_buffers;

cv::Mat cleanRoi(const cv::Mat& silhouette, const cv::Rect& roi, const PreprocessParams& p)
{
  WorkBuffers& buf = work_buffers;
  buf.fit(roi.size());
  const cv::Mat src = silhouette(roi);
  cv::Mat a = buf.view(buf.a, roi.size()), b = buf.view(buf.b, roi.size());
  cv::Mat work = src;  // read-only until the first filter writes into a or b
  bool zero_or_255 = false;  // work's pixels are all 0 or 255
  if (p.sigma >= 1.0 && p.morph_size > 1)
  {
    if (buf.element_size != p.morph_size)
    {
      buf.element = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.morph_size, p.morph_size));
      buf.element_size = p.morph_size;
      if (p.morph_size > 127 || !kernelRuns(buf.element, &buf.element_runs))  // bit rows shift by < 64
        buf.element_runs.runs.clear();
    }
    // A 0/255 silhouette (the usual one) is closed on bits, 64 pixels a word: the same pixels.
    zero_or_255 = !buf.element_runs.runs.empty() && closeZeroOr255(src, a, buf.element_runs, buf.bits);
    if (!zero_or_255)
      cv::morphologyEx(src, a, cv::MORPH_CLOSE, buf.element, cv::Point(-1, -1), 1,
                       cv::BORDER_CONSTANT | cv::BORDER_ISOLATED, 0);
    work = a;
  }
  if (p.sigma > 0.0)
  {
    // Blur and threshold as cv::GaussianBlur + cv::threshold, bit for bit (fixed_gaussian.hpp): of a 0/255
    // image in 16-bit lanes near the figure's pixels, else the blur only in the band along the edges.
    const int w = 1 + 2 * static_cast<int>(2.5 * p.sigma);  // kernel width, eq. 4.2
    cv::Mat& out = work.data == a.data ? b : a;
    if (!zero_or_255 || !gaussianThresholdZeroOr255(work, out, w, p.sigma, p.threshold))
      gaussianThreshold(work, out, w, p.sigma, p.threshold, buf.band);
    return out;
  }
  cv::Mat& out = work.data == a.data ? a : (work.data == b.data ? b : a);
  cv::threshold(work, out, p.threshold, 255, cv::THRESH_BINARY);
  return out;
}

// Difference of Gaussians, eq. 4.4, on the binary figure: the zero crossing is a 1-px contour.
std::vector<cv::Point2f> dogEdgePixels(const cv::Mat& binary, const cv::Point& offset, const PreprocessParams& p)
{
  cv::Mat f;
  binary.convertTo(f, CV_32F, 1.0 / 255.0);
  const double s1 = std::max(p.sigma, 0.3);
  const double s2 = s1 + std::max(p.dog_delta, 0.05);
  cv::Mat g1, g2;
  const int w2 = 1 + 2 * static_cast<int>(2.5 * s2 + 0.5);
  cv::GaussianBlur(f, g1, cv::Size(w2, w2), s1, s1, cv::BORDER_CONSTANT);
  cv::GaussianBlur(f, g2, cv::Size(w2, w2), s2, s2, cv::BORDER_CONSTANT);
  const cv::Mat dog = g1 - g2;
  std::vector<cv::Point2f> edges;
  constexpr float kEps = 1e-3f;  // flat regions give DoG ~ 0 with float noise: not a crossing
  // An edge pixel is a figure pixel with DoG >= 0 next to a pixel with DoG < 0 (sign change), inside the
  // figure so the sample lies on the silhouette.
  for (int y = 0; y < dog.rows; ++y)
  {
    const float* row = dog.ptr<float>(y);
    const uchar* in = binary.ptr<uchar>(y);
    for (int x = 0; x < dog.cols; ++x)
    {
      if (!in[x] || row[x] < kEps)
        continue;
      bool crossing = x == 0 || y == 0 || x == dog.cols - 1 || y == dog.rows - 1;
      if (!crossing)
        crossing = row[x - 1] < -kEps || row[x + 1] < -kEps || dog.ptr<float>(y - 1)[x] < -kEps ||
                   dog.ptr<float>(y + 1)[x] < -kEps || !in[x - 1] || !in[x + 1] || !binary.ptr<uchar>(y - 1)[x] ||
                   !binary.ptr<uchar>(y + 1)[x];
      if (crossing)
        edges.emplace_back(static_cast<float>(x + offset.x), static_cast<float>(y + offset.y));
    }
  }
  return edges;
}

// Two people whose hands touch are one component joined by a thin bridge. Between two expected people inside a
// component, its thinnest column is cut when it holds at most max_bridge * the component's height pixels.
void cutBridges(std::vector<std::vector<cv::Point>>& contours, const std::vector<cv::Point2f>& people,
                double max_bridge)
{
  std::vector<std::vector<cv::Point>> out;
  out.reserve(contours.size() + people.size());
  for (auto& contour : contours)
  {
    const cv::Rect box = cv::boundingRect(contour);
    std::vector<float> xs;
    for (const cv::Point2f& q : people)
      if (box.contains(cv::Point(cvFloor(q.x), cvFloor(q.y))))
        xs.push_back(q.x - static_cast<float>(box.x));
    if (xs.size() < 2)
    {
      out.push_back(std::move(contour));
      continue;
    }
    cv::Mat mask = cv::Mat::zeros(box.size(), CV_8UC1);
    cv::drawContours(mask, std::vector<std::vector<cv::Point>>{contour}, 0, cv::Scalar(1), cv::FILLED, cv::LINE_8,
                     cv::noArray(), 0, -box.tl());
    cv::Mat columns;
    cv::reduce(mask, columns, 0, cv::REDUCE_SUM, CV_32S);
    std::sort(xs.begin(), xs.end());
    bool cut = false;
    for (size_t i = 0; i + 1 < xs.size(); ++i)
    {
      const int a = std::max(0, cvCeil(xs[i])), b = std::min(box.width - 1, cvFloor(xs[i + 1]));
      int thinnest = -1;
      for (int x = a; x <= b; ++x)
        if (thinnest < 0 || columns.at<int>(0, x) < columns.at<int>(0, thinnest))
          thinnest = x;
      if (thinnest >= 0 && columns.at<int>(0, thinnest) <= max_bridge * box.height)
      {
        mask.col(thinnest).setTo(0);
        cut = true;
      }
    }
    if (!cut)
    {
      out.push_back(std::move(contour));
      continue;
    }
    std::vector<std::vector<cv::Point>> pieces;
    externalContours(mask, pieces, box.tl());  // cv::findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE)
    for (auto& piece : pieces)
      out.push_back(std::move(piece));
  }
  contours = std::move(out);
}
}  // namespace

std::vector<PreprocessResult> preprocessFigures(const cv::Mat& silhouette, const PreprocessParams& p, int max_figures,
                                               double min_fraction, const std::vector<cv::Point2f>& people,
                                               double max_bridge, double min_image_fraction)
{
  std::vector<PreprocessResult> figures;
  if (silhouette.empty() || silhouette.type() != CV_8UC1 || max_figures < 1)
    return figures;

  // Work only around the non-zero pixels: everything below is local, and a margin keeps the closing and
  // the blur from being cut at the ROI edge.
  const cv::Rect nonzero = nonZeroBounds(silhouette);
  if (nonzero.area() == 0)
    return figures;
  const int margin = std::max(p.roi_margin, p.morph_size + static_cast<int>(3.0 * p.sigma + p.dog_delta) + 2);
  const cv::Rect roi = grow(nonzero, margin, silhouette.size());
  cv::Mat binary = cleanRoi(silhouette, roi, p);

  std::vector<std::vector<cv::Point>> contours;
  externalContours(binary, contours, roi.tl());  // cv::findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE)
  binary.release();
  work_buffers.capAfterFrame();
  if (people.size() >= 2 && max_bridge > 0.0)
    cutBridges(contours, people, max_bridge);
  std::vector<std::pair<double, size_t>> by_area;
  by_area.reserve(contours.size());
  for (size_t i = 0; i < contours.size(); ++i)
    by_area.emplace_back(cv::contourArea(contours[i]), i);
  std::stable_sort(by_area.begin(), by_area.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (by_area.empty())
    return figures;
  // Thesis 6.3.1: each connected component big enough is a figure of its own, segmented alone, so no segment
  // can bridge two people. A fraction of the largest keeps limbs cut off by noise from becoming people; a
  // fraction of the image keeps a far person who is small beside a near one.
  const double floor = std::max({p.min_figure_area, 1.0, min_fraction * by_area.front().first,
                                 min_image_fraction * static_cast<double>(silhouette.total())});
  for (const auto& [area, i] : by_area)
  {
    if (area < floor || static_cast<int>(figures.size()) >= max_figures)
      break;
    PreprocessResult result;
    // A component with its holes filled is a figure (3.5.1: filling closes holes). Only the DoG path needs it
    // as pixels; the contour path stays allocation-light.
    result.figure_box = cv::boundingRect(contours[i]);
    if (p.mode == PreprocessMode::ThesisDoG)
    {
      const cv::Rect box = grow(result.figure_box, 2, silhouette.size());
      result.mask_roi = box;
      result.mask = cv::Mat::zeros(box.size(), CV_8UC1);
      cv::drawContours(result.mask, contours, static_cast<int>(i), cv::Scalar(255), cv::FILLED, cv::LINE_8,
                       cv::noArray(), 0, -box.tl());
      result.edge_points = dogEdgePixels(result.mask, box.tl(), p);
    }
    result.outer_contour = std::move(contours[i]);
    figures.push_back(std::move(result));
  }
  return figures;
}

cv::Rect nonZeroBounds(const cv::Mat& image)
{
  CV_Assert(image.type() == CV_8UC1);
  const int rows = image.rows, cols = image.cols;
  int top = 0;
  while (top < rows && allZero(image.ptr<uchar>(top), cols))
    ++top;
  if (top == rows)
    return cv::Rect();
  int bottom = rows - 1;
  while (allZero(image.ptr<uchar>(bottom), cols))
    --bottom;
  int left = cols, right = -1;
  for (int y = top; y <= bottom; ++y)
  {
    const uchar* row = image.ptr<uchar>(y);
    left = std::min(left, firstNonZero(row, left));  // only left of the box so far
    const int last = lastNonZero(row + right + 1, cols - right - 1);
    if (last >= 0)
      right += 1 + last;
  }
  return cv::Rect(left, top, right - left + 1, bottom - top + 1);
}

std::size_t preprocessWorkBufferBytes()
{
  return work_buffers.bytes();
}

PreprocessResult preprocess(const cv::Mat& silhouette, const PreprocessParams& p)
{
  std::vector<PreprocessResult> figures = preprocessFigures(silhouette, p, 1, 0.0, {}, 0.0);
  return figures.empty() ? PreprocessResult() : std::move(figures.front());
}

}  // namespace torso_tracker
