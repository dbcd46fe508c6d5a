#include <torso_tracker/inscribed_ball.hpp>
#include <torso_tracker/work_buffers.hpp>

#include "chamfer_row.hpp"
#include "depth_classify.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <climits>
#include <vector>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace torso_tracker
{
namespace
{
// OpenCV's DIST_L2 / DIST_MASK_5 weights in its 16.16 fixed point (CV_FLT_TO_FIX of 1, 1.4f, 2.1969f).
constexpr int kShift = 16;
constexpr int kBorder = 2;             // the 5x5 mask reaches two pixels
constexpr int kFar = INT_MAX >> 2;     // outside the image: never the nearest (a zero pixel always is nearer)
const int kHv = cvRound(1.0f * (1 << kShift));
const int kDiag = cvRound(1.4f * (1 << kShift));
const int kLong = cvRound(2.1969f * (1 << kShift));

// The kBorder rows and columns around the image (the passes write every pixel inside).
void farBorder(int* t, int step, int rows)
{
  std::fill(t, t + kBorder * step, kFar);
  std::fill(t + (rows - kBorder) * step, t + rows * step, kFar);
  for (int y = kBorder; y < rows - kBorder; ++y)
  {
    int* r = t + y * step;
    std::fill(r, r + kBorder, kFar);
    std::fill(r + step - kBorder, r + step, kFar);
  }
}

const chamfer_detail::Weights kWeights{kHv, kDiag, kLong};

// chamfer_row.hpp's row step (the scalar passes without AVX2).
void rowNeighbours(const int* n1, const int* n2, int* out, int width)
{
  chamfer_detail::rowNeighbours(n1, n2, out, width, kWeights);
}

// The columns [*first, *last] of a row from its first to its last non-zero pixel; empty when first > last. Outside
// them the pixels are zero, their distance 0 in both passes, so the passes work on these columns only.
void nonZeroSpan(const uint8_t* s, int width, int* first, int* last)
{
  int i = 0;
  bool found = false;
#ifdef __SSE2__
  const __m128i zero = _mm_setzero_si128();
  for (; i + 16 <= width; i += 16)
  {
    const int eq = _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + i)), zero));
    if (eq != 0xFFFF)
    {
      i += __builtin_ctz(~eq & 0xFFFF);  // the first non-zero byte of the 16
      found = true;
      break;
    }
  }
#endif
  while (!found && i < width && !s[i])
    ++i;
  *first = i;
  int j = width;  // s[j, width) is zero
  found = false;
#ifdef __SSE2__
  for (; j - 16 >= i; j -= 16)
  {
    const int eq =
        _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + j - 16)), zero));
    if (eq != 0xFFFF)
    {
      j += (31 - __builtin_clz(~eq & 0xFFFF)) - 15;  // one past the last non-zero byte of the 16
      found = true;
      break;
    }
  }
#endif
  while (!found && j > i && !s[j - 1])
    --j;
  *last = j - 1;
}

// OpenCV's forward pass into t (rows of `step` ints, kBorder rows and columns of kFar around): a zero pixel is
// 0, another the minimum over the rows above and its left neighbour. (Its backward pass updates only values
// above the straight weight; the minimum taken everywhere is the same, as no neighbour gives less than that.)
// Each row's span of non-zero pixels goes to spans (first, last).
void forwardPass(const cv::Mat& mask, int* t, int step, std::vector<cv::Vec2i>& spans, bool avx2)
{
  spans.resize(static_cast<size_t>(mask.rows));
  for (int y = 0; y < mask.rows; ++y)
  {
    const uint8_t* s = mask.ptr<uint8_t>(y);
    int* r = t + (y + kBorder) * step + kBorder;
    int first, last;
    nonZeroSpan(s, mask.cols, &first, &last);
    spans[static_cast<size_t>(y)] = {first, last};
    std::fill(r, r + mask.cols, 0);
    if (first > last)
      continue;
    if (avx2 && chamfer_detail::forwardRowAvx2(s + first, r + first, step, last - first + 1, kFar, kWeights))
      continue;
    for (int x = first; x <= last; ++x)
      r[x] = s[x] ? kFar : 0;
    rowNeighbours(r - step + first, r - 2 * step + first, r + first, last - first + 1);
    int left = r[first - 1];
    for (int x = first; x <= last; ++x)
      left = r[x] = std::min(r[x], left + kHv);
  }
}

// Backward pass, keeping the largest distance and its first position in raster order: rows run upwards, so
// a row whose maximum ties the best so far moves the position up, and in that row the first column is taken
// (a row without non-zero pixels: 0 at its column 0). Integer maxima are the float maxima while distances are
// below 2^24 (radius 256 px), which the caller checks.
InscribedBall backwardPass(const cv::Size& size, int* t, int step, const std::vector<cv::Vec2i>& spans, int* best,
                           bool avx2)
{
  InscribedBall ball;
  *best = -1;
  for (int y = size.height - 1; y >= 0; --y)
  {
    int* r = t + (y + kBorder) * step + kBorder;
    const int first = spans[static_cast<size_t>(y)][0], last = spans[static_cast<size_t>(y)][1];
    int row_max = 0, at = 0;
    if (first <= last)
    {
      if (!avx2 || !chamfer_detail::backwardRowAvx2(r + first, step, last - first + 1, kWeights, &row_max))
      {
        rowNeighbours(r + step + first, r + 2 * step + first, r + first, last - first + 1);
        int right = r[last + 1];
        for (int x = last; x >= first; --x)
          right = r[x] = std::min(r[x], right + kHv);
        row_max = *std::max_element(r + first, r + last + 1);
      }
      at = static_cast<int>(std::find(r + first, r + last + 1, row_max) - r);
    }
    if (row_max >= *best)
    {
      *best = row_max;
      ball.at = cv::Point(at, y);
    }
  }
  ball.radius = static_cast<float>(*best) * (1.f / (1 << kShift));  // as cv::distanceTransform converts
  return ball;
}
}  // namespace

InscribedBall inscribedBall(const cv::Mat& mask)
{
  CV_Assert(mask.type() == CV_8UC1);
  if (mask.empty())
    return {};
  // Kept between calls: a carving measures several pieces a frame; a huge one's buffer is not kept (issue 19).
  thread_local std::vector<int> buf;
  const int step = mask.cols + 2 * kBorder, rows = mask.rows + 2 * kBorder;
  buf.resize(static_cast<size_t>(step) * static_cast<size_t>(rows));
  farBorder(buf.data(), step, rows);
  InscribedBall ball;
  int best = 0;
  const bool any_zero = cv::countNonZero(mask) < static_cast<int>(mask.total());
  if (any_zero)
  {
    thread_local std::vector<cv::Vec2i> spans;
    const bool avx2 = depth_detail::avx2Available();
    forwardPass(mask, buf.data(), step, spans, avx2);
    ball = backwardPass(mask.size(), buf.data(), step, spans, &best, avx2);
  }
  if (!any_zero || best >= (1 << 24))  // measured from the far border only, or floats that round: OpenCV's
  {
    cv::Mat dist;
    cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_5);
    double radius = 0.0;
    cv::minMaxLoc(dist, nullptr, &radius, nullptr, &ball.at);
    ball.radius = static_cast<float>(radius);
  }
  if (buf.capacity() * sizeof(int) > BufferShrinkPolicy::kKeepBytes)
    std::vector<int>().swap(buf);
  return ball;
}
}  // namespace torso_tracker
