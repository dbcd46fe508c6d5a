#include <torso_tracker/outer_contour.hpp>
#include <torso_tracker/work_buffers.hpp>

#include <algorithm>
#include <cstring>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace torso_tracker
{
namespace
{
// Chain code directions as OpenCV numbers them: 0 right, then counter-clockwise in image coordinates.
const cv::Point kCode[8] = {{1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}};

bool zeroBorder(const cv::Mat& mask)
{
  const auto zero = [](const uint8_t* p, int n) { return std::all_of(p, p + n, [](uint8_t v) { return v == 0; }); };
  if (!zero(mask.ptr<uint8_t>(0), mask.cols) || !zero(mask.ptr<uint8_t>(mask.rows - 1), mask.cols))
    return false;
  for (int y = 1; y < mask.rows - 1; ++y)
    if (mask.ptr<uint8_t>(y)[0] || mask.ptr<uint8_t>(y)[mask.cols - 1])
      return false;
  return true;
}

// Suzuki's outer border following from i0 (the component's first pixel, whose left neighbour is zero), in
// OpenCV's order: the first neighbour clockwise from the left is where the trace returns to; each step searches
// counter-clockwise from the way back; a point is written where the direction changes (CHAIN_APPROX_SIMPLE).
void follow(const uint8_t* i0, int step, cv::Point pt, std::vector<cv::Point>& out)
{
  int delta[16];
  for (int s = 0; s < 16; ++s)
    delta[s] = kCode[s & 7].x + kCode[s & 7].y * step;
  int s = 4;
  const uint8_t* i1;
  do
  {
    s = (s - 1) & 7;
    i1 = i0 + delta[s];
  } while (*i1 == 0 && s != 4);
  if (s == 4)
  {
    out.push_back(pt);  // a single pixel
    return;
  }
  const uint8_t *i3 = i0, *i4 = i0;
  int prev_s = s ^ 4;
  for (;;)
  {
    while (s < 15)
    {
      i4 = i3 + delta[++s];
      if (*i4)
        break;
    }
    s &= 7;
    if (s != prev_s)
    {
      out.push_back(pt);
      prev_s = s;
    }
    pt += kCode[s];
    if (i4 == i0 && i3 == i1)
      return;
    i3 = i4;
    s = (s + 4) & 7;
  }
}

// Suzuki's outer border following as OpenCV's findContours does it on its bordered 0/1 copy (schar), CHAIN_APPROX_NONE:
// every step's point, and each visited pixel marked -126 when the search passed its right neighbour (background
// there), else 2 when still unmarked.
void traceMarking(int8_t* i0, int step, cv::Point pt, std::vector<cv::Point>& out)
{
  int delta[16];
  for (int s = 0; s < 16; ++s)
    delta[s] = kCode[s & 7].x + kCode[s & 7].y * step;
  constexpr int8_t kRight = -126, kMarked = 2;
  int s = 4;
  int8_t* i1;
  do
  {
    s = (s - 1) & 7;
    i1 = i0 + delta[s];
  } while (*i1 == 0 && s != 4);
  if (s == 4)  // an outer start's left neighbour is background: nothing around it
  {
    *i0 = kRight;  // a single pixel
    out.push_back(pt);
    return;
  }
  int8_t* i3 = i0;
  for (;;)
  {
    const int s_end = s;
    int8_t* i4;
    do
      i4 = i3 + delta[++s];
    while (*i4 == 0);
    s &= 7;
    if (static_cast<unsigned>(s - 1) < static_cast<unsigned>(s_end))
      *i3 = kRight;
    else if (*i3 == 1)
      *i3 = kMarked;
    out.push_back(pt);
    pt += kCode[s];
    if (i4 == i0 && i3 == i1)
      return;
    i3 = i4;
    s = (s + 4) & 7;
  }
}

// The first x in [x, end) with row[x] != v, or end.
int skipEqual(const int8_t* row, int x, int end, int8_t v)
{
#ifdef __SSE2__
  const __m128i vv = _mm_set1_epi8(static_cast<char>(v));
  const auto equal = [&](int at) {
    return _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + at)), vv);
  };
  for (; x + 32 <= end; x += 32)
  {
    const __m128i a = equal(x), b = equal(x + 16);
    if (_mm_movemask_epi8(_mm_and_si128(a, b)) != 0xFFFF)
    {
      const unsigned eq = static_cast<unsigned>(_mm_movemask_epi8(a)) | static_cast<unsigned>(_mm_movemask_epi8(b)) << 16;
      return x + __builtin_ctz(~eq);
    }
  }
  for (; x + 16 <= end; x += 16)
  {
    const int eq = _mm_movemask_epi8(equal(x));
    if (eq != 0xFFFF)
      return x + __builtin_ctz(~eq & 0xFFFF);
  }
  if (x < end && end >= 16)
  {
    // The last 16 bytes before end (the row's start and the border row above keep the load inside the copy),
    // the lanes before x counted as equal.
    const unsigned eq = static_cast<unsigned>(_mm_movemask_epi8(equal(end - 16))) | ((1u << (x - end + 16)) - 1u);
    return eq == 0xFFFF ? end : end - 16 + __builtin_ctz(~eq & 0xFFFF);
  }
#endif
  while (x < end && row[x] == v)
    ++x;
  return x;
}
}  // namespace

void externalContours(const cv::Mat& binary, std::vector<std::vector<cv::Point>>& out, cv::Point offset)
{
  CV_Assert(binary.type() == CV_8UC1);
  out.clear();
  if (binary.empty())
    return;
  // OpenCV's copy: one zero pixel around, every non-zero byte 1.
  const int w = binary.cols + 2, h = binary.rows + 2;
  thread_local std::vector<int8_t> buf;
  buf.resize(static_cast<size_t>(w) * static_cast<size_t>(h));
  std::memset(buf.data(), 0, static_cast<size_t>(w));
  std::memset(buf.data() + static_cast<size_t>(h - 1) * static_cast<size_t>(w), 0, static_cast<size_t>(w));
  for (int y = 0; y < binary.rows; ++y)
  {
    const uint8_t* src = binary.ptr<uint8_t>(y);
    int8_t* dst = buf.data() + static_cast<size_t>(y + 1) * static_cast<size_t>(w) + 1;
    dst[-1] = 0;
    dst[binary.cols] = 0;
    int x = 0;
#ifdef __SSE2__
    const __m128i one = _mm_set1_epi8(1);
    const auto copy16 = [&](int at) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + at),
                       _mm_min_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(src + at)), one));
    };
    for (; x + 16 <= binary.cols; x += 16)
      copy16(x);
    if (x < binary.cols && binary.cols >= 16)
    {
      copy16(binary.cols - 16);  // the last 16 again: the same bytes where they overlap
      x = binary.cols;
    }
#endif
    for (; x < binary.cols; ++x)
      dst[x] = src[x] ? 1 : 0;
  }
  // Rows and columns 1 .. size - 2 of the copy, as cvFindNextContour scans them in RETR_EXTERNAL.
  std::vector<std::vector<cv::Point>> found;
  for (int y = 1; y < h - 1; ++y)
  {
    int8_t* row = buf.data() + static_cast<size_t>(y) * static_cast<size_t>(w);
    int lnbd = 0;  // the last marked pixel passed on this row (column 0: the zero border)
    int8_t prev = 0;
    for (int x = 1; x < w - 1; ++x)
    {
      x = skipEqual(row, x, w - 1, prev);
      if (x >= w - 1)
        break;
      const int8_t p = row[x];
      if (prev == 0 && p == 1)
      {
        if (row[lnbd] <= 0)
        {
          found.emplace_back();
          found.back().reserve(static_cast<size_t>(2 * (w + h)));  // a convex figure's border at most; longer ones grow
          traceMarking(row + x, w, cv::Point(x - 1 + offset.x, y - 1 + offset.y), found.back());
          prev = row[x];  // OpenCV resumes after the start pixel with its mark, lnbd not moved to it
          continue;
        }
      }
      else if (p == 0 && prev >= 1 && (prev & -2))
        lnbd = x - 1;  // a hole's start (not traced in this mode)
      prev = p;
      if (prev & -2)
        lnbd = x;
    }
  }
  out.reserve(found.size());
  for (auto it = found.rbegin(); it != found.rend(); ++it)
    out.push_back(std::move(*it));
  if (buf.capacity() > BufferShrinkPolicy::kKeepBytes)  // a huge image's copy is not kept (issue 19)
    std::vector<int8_t>().swap(buf);
}

bool outerContour(const cv::Mat& mask, std::vector<cv::Point>& out)
{
  CV_Assert(mask.type() == CV_8UC1);
  out.clear();
  if (mask.rows < 3 || mask.cols < 3 || !zeroBorder(mask))
    return false;
  for (int y = 1; y < mask.rows - 1; ++y)
  {
    const uint8_t* row = mask.ptr<uint8_t>(y);
    const uint8_t* first = std::find_if(row, row + mask.cols, [](uint8_t v) { return v != 0; });
    if (first != row + mask.cols)
    {
      follow(first, static_cast<int>(mask.step), cv::Point(static_cast<int>(first - row), y), out);
      return true;
    }
  }
  return false;
}
}  // namespace torso_tracker
