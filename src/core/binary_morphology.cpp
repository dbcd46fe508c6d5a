// Binary erosion and dilation on bit rows: a horizontal run is an OR / AND of shifted words, the kernel's
// rows an OR / AND of those rows.
#include <torso_tracker/binary_morphology.hpp>

#include "depth_classify.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <cstring>

namespace torso_tracker
{
bool kernelRuns(const cv::Mat& kernel, KernelRuns* out)
{
  out->runs.clear();
  const int ax = kernel.cols / 2, ay = kernel.rows / 2;
  for (int r = 0; r < kernel.rows; ++r)
  {
    const uint8_t* k = kernel.ptr<uint8_t>(r);
    int first = -1, last = -1, cells = 0;
    for (int c = 0; c < kernel.cols; ++c)
      if (k[c])
      {
        first = first < 0 ? c : first;
        last = c;
        ++cells;
      }
    if (cells == 0)
      continue;
    if (cells != last - first + 1)
      return false;
    out->runs.push_back({r - ay, first - ax, last - ax});
  }
  return true;
}

void BitImage::create(cv::Size size)
{
  size_ = size;
  words_ = (size.width + 63) / 64;
  bits_.assign(static_cast<size_t>(words_) * static_cast<size_t>(size.height), 0);
}

void BitImage::clearTail()
{
  const int spare = words_ * 64 - size_.width;
  if (spare == 0)
    return;
  const uint64_t keep = ~uint64_t(0) >> spare;
  for (int r = 0; r < size_.height; ++r)
    row(r)[words_ - 1] &= keep;
}

void BitImage::fromMask(const cv::Mat& mask)
{
  const bool avx2 = depth_detail::avx2Available();
  for (int r = 0; r < size_.height; ++r)
  {
    const uint8_t* m = mask.ptr<uint8_t>(r);
    uint64_t* out = row(r);
    std::fill(out, out + words_, 0);
    int c = avx2 ? depth_detail::packRowAvx2(m, out, size_.width) : 0;
#if CV_SIMD128
    const cv::v_uint8x16 zero = cv::v_setzero_u8();
    for (; c + 16 <= size_.width; c += 16)
      out[c / 64] |= static_cast<uint64_t>(cv::v_signmask(cv::v_load(m + c) != zero)) << (c % 64);
#endif
    for (; c < size_.width; ++c)
      if (m[c])
        out[c / 64] |= uint64_t(1) << (c % 64);
  }
}

namespace
{
// 8 mask bytes (0 / 255) per value of a byte of bits.
struct ByteTable
{
  ByteTable()
  {
    for (int v = 0; v < 256; ++v)
    {
      uint8_t b[8];
      for (int i = 0; i < 8; ++i)
        b[i] = (v >> i) & 1 ? 255 : 0;
      std::memcpy(&bytes[v], b, 8);
    }
  }
  uint64_t bytes[256];
};
const ByteTable kByteTable;
}  // namespace

void BitImage::toMask(cv::Mat& mask) const
{
  const bool avx2 = depth_detail::avx2Available();
  for (int r = 0; r < size_.height; ++r)
  {
    const uint64_t* in = row(r);
    uint8_t* m = mask.ptr<uint8_t>(r);
    int c = avx2 ? depth_detail::unpackRowAvx2(in, m, size_.width) : 0;
    for (; c + 8 <= size_.width; c += 8)
      std::memcpy(m + c, &kByteTable.bytes[(in[c / 64] >> (c % 64)) & 0xff], 8);
    for (; c < size_.width; ++c)
      m[c] = (in[c / 64] >> (c % 64)) & 1 ? 255 : 0;
  }
}

namespace
{
// dst row = OR (Dilate) or AND over x in x0..x1 (|x| < 64) of the src row shifted so that bit c holds bit c + x,
// the words outside the row 0.
template <bool Dilate>
void horizontalRow(const uint64_t* src, uint64_t* dst, int n, int x0, int x1)
{
  for (int w = 0; w < n; ++w)
  {
    const uint64_t here = src[w], before = w > 0 ? src[w - 1] : 0, after = w + 1 < n ? src[w + 1] : 0;
    uint64_t acc = Dilate ? uint64_t(0) : ~uint64_t(0);
    for (int x = x0; x <= x1; ++x)
    {
      const uint64_t v = x > 0 ? (here >> x) | (after << (64 - x)) : x < 0 ? (here << -x) | (before >> (64 + x)) : here;
      acc = Dilate ? acc | v : acc & v;
    }
    dst[w] = acc;
  }
}

template <bool Dilate>
void verticalRow(uint64_t* out, const uint64_t* in, int n)
{
  for (int w = 0; w < n; ++w)
    out[w] = Dilate ? out[w] | in[w] : out[w] & in[w];
}
}  // namespace

namespace
{
// Every run of the kernel the same columns, on consecutive rows (a rectangle, as the closing's square).
bool rectangle(const KernelRuns& kernel)
{
  const auto& runs = kernel.runs;
  for (size_t i = 1; i < runs.size(); ++i)
    if (runs[i].x0 != runs[0].x0 || runs[i].x1 != runs[0].x1 || runs[i].dy != runs[0].dy + static_cast<int>(i))
      return false;
  return !runs.empty();
}

// A rectangle's rows (every run the same columns, on rows dy0..dy1): each output row the OR (AND) of those rows
// around it of the one horizontal image h, as morphBits' loop over the runs takes them (the AND is 0 where a row
// is outside the image).
void verticalRectangle(const BitImage& h, BitImage& dst, int dy0, int dy1, bool dilate)
{
  const int rows = h.size().height, n = h.words();
  for (int r = 0; r < rows; ++r)
  {
    uint64_t* out = dst.row(r);
    const int lo = std::max(r + dy0, 0), hi = std::min(r + dy1, rows - 1);
    if ((!dilate && (r + dy0 < 0 || r + dy1 >= rows)) || lo > hi)
    {
      std::fill(out, out + n, uint64_t(0));
      continue;
    }
    if (hi - lo == 2)
    {
      const uint64_t *a = h.row(lo), *b = h.row(lo + 1), *c = h.row(hi);
      for (int w = 0; w < n; ++w)
        out[w] = dilate ? a[w] | b[w] | c[w] : a[w] & b[w] & c[w];
      continue;
    }
    std::copy(h.row(lo), h.row(lo) + n, out);
    for (int k = lo + 1; k <= hi; ++k)
      if (dilate)
        verticalRow<true>(out, h.row(k), n);
      else
        verticalRow<false>(out, h.row(k), n);
  }
  dst.clearTail();
}
}  // namespace

void morphBits(const BitImage& src, BitImage& dst, const KernelRuns& kernel, bool dilate, MorphScratch& scratch)
{
  const cv::Size size = src.size();
  const int n = src.words();
  if (dst.size() != size)
    dst.create(size);
  // One horizontally filtered image per run (the run (0, 0) is src itself).
  std::vector<const BitImage*>& rows_of = scratch.rows_of;  // kept: no allocation per call
  rows_of.assign(kernel.runs.size(), &src);
  if (scratch.horizontal.size() < kernel.runs.size())
    scratch.horizontal.resize(kernel.runs.size());  // before any pointer into it is taken
  size_t used = 0;
  for (size_t i = 0; i < kernel.runs.size(); ++i)
  {
    const KernelRuns::Run& run = kernel.runs[i];
    if (run.x0 == 0 && run.x1 == 0)
      continue;
    bool done = false;  // the same run on an earlier kernel row: its image is reused
    for (size_t j = 0; j < i && !done; ++j)
      if (kernel.runs[j].x0 == run.x0 && kernel.runs[j].x1 == run.x1)
      {
        rows_of[i] = rows_of[j];
        done = true;
      }
    if (done)
      continue;
    BitImage& h = scratch.horizontal[used++];
    if (h.size() != size)
      h.create(size);
    for (int r = 0; r < size.height; ++r)  // a branch, not a function pointer: the rows inline
      if (dilate)
        horizontalRow<true>(src.row(r), h.row(r), n, run.x0, run.x1);
      else
        horizontalRow<false>(src.row(r), h.row(r), n, run.x0, run.x1);
    h.clearTail();
    rows_of[i] = &h;
  }
  if (rectangle(kernel))
  {
    verticalRectangle(*rows_of.front(), dst, kernel.runs.front().dy, kernel.runs.back().dy, dilate);
    return;
  }
  for (int r = 0; r < size.height; ++r)
  {
    uint64_t* out = dst.row(r);
    std::fill(out, out + n, dilate ? uint64_t(0) : ~uint64_t(0));
    for (size_t i = 0; i < kernel.runs.size(); ++i)
    {
      const int sr = r + kernel.runs[i].dy;
      if (sr < 0 || sr >= size.height)
      {
        if (!dilate)
          std::fill(out, out + n, uint64_t(0));  // the border (0) is in the minimum
        continue;
      }
      if (dilate)
        verticalRow<true>(out, rows_of[i]->row(sr), n);
      else
        verticalRow<false>(out, rows_of[i]->row(sr), n);
    }
  }
  dst.clearTail();
}

namespace
{
bool zeroOr255(const cv::Mat& m)
{
  for (int r = 0; r < m.rows; ++r)
  {
    const uint8_t* p = m.ptr<uint8_t>(r);
    uint8_t other = 0;  // no early exit: the loop vectorises
    for (int c = 0; c < m.cols; ++c)
      other |= static_cast<uint8_t>(static_cast<uint8_t>(p[c] + 1) > 1);
    if (other)
      return false;
  }
  return true;
}

std::size_t bitBytes(const BitImage& b)
{
  return static_cast<std::size_t>(b.words()) * static_cast<std::size_t>(b.size().height) * sizeof(uint64_t);
}
}  // namespace

std::size_t BitClosing::bytes() const
{
  std::size_t n = bitBytes(a) + bitBytes(b);
  for (const BitImage& h : scratch.horizontal)
    n += bitBytes(h);
  return n;
}

bool closeZeroOr255(const cv::Mat& src, cv::Mat& dst, const KernelRuns& kernel, BitClosing& work)
{
  CV_Assert(src.type() == CV_8UC1 && dst.type() == CV_8UC1 && dst.size() == src.size());
  if (!zeroOr255(src))
    return false;
  if (work.a.size() != src.size())
    work.a.create(src.size());
  work.a.fromMask(src);
  morphBits(work.a, work.b, kernel, true, work.scratch);
  morphBits(work.b, work.a, kernel, false, work.scratch);
  work.a.toMask(dst);
  return true;
}
}  // namespace torso_tracker
