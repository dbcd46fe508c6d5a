#include <torso_tracker/fixed_gaussian.hpp>

#include "depth_classify.hpp"
#include "fixed_gaussian_avx2.hpp"

#include <opencv2/imgproc.hpp>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace torso_tracker
{
namespace
{
constexpr int kBorder = cv::BORDER_CONSTANT | cv::BORDER_ISOLATED;

// OpenCV's bit-exact 8-bit Gaussian (smooth.simd.hpp): a row pass of 8.8 fixed-point weights (raw integers
// summing to 256) gives exact 16-bit sums, the column pass multiplies them by the same weights into 16.16
// and rounds half up: out = (sum_j k_j sum_i k_i p(y + j, x + i) + 2^15) >> 16, zero outside the image.
struct Kernel
{
  int w = 0;
  double sigma = 0.0;
  bool exact = false;
  std::vector<int> k;
};

int blurAt(const cv::Mat& s, int y, int x, const int* k, int h)
{
  int acc = 0;
  const bool inside_x = x >= h && x + h < s.cols;
  for (int j = -h; j <= h; ++j)
  {
    const int r = y + j;
    if (r < 0 || r >= s.rows)
      continue;
    const uchar* row = s.ptr<uchar>(r) + x;
    int sum = 0;
    if (inside_x)
    {
      sum = k[h] * row[0];
      for (int i = 1; i <= h; ++i)
        sum += k[h + i] * (row[-i] + row[i]);
    }
    else
      for (int i = -h; i <= h; ++i)
        if (x + i >= 0 && x + i < s.cols)
          sum += k[h + i] * row[i];
    acc += k[h + j] * sum;
  }
  return (acc + (1 << 15)) >> 16;
}

// The weights as OpenCV uses them: blurring one 255 pixel with a w x 1 kernel (the column kernel of size 1 is
// exactly one) gives floor(255 k / 256 + 1/2) = k for every k < 128. Then checked on a test image.
void probe(Kernel& K)
{
  const int h = K.w / 2;
  K.exact = false;
  K.k.assign(static_cast<size_t>(K.w), 0);
  if (K.w < 3 || K.w % 2 == 0 || K.w > 63)
    return;
  cv::Mat impulse = cv::Mat::zeros(1, K.w, CV_8UC1), out;
  impulse.at<uchar>(0, h) = 255;
  cv::GaussianBlur(impulse, out, cv::Size(K.w, 1), K.sigma, K.sigma, kBorder);
  int sum = 0;
  for (int i = 0; i < K.w; ++i)
  {
    K.k[static_cast<size_t>(i)] = out.at<uchar>(0, K.w - 1 - i);
    sum += K.k[static_cast<size_t>(i)];
    if (K.k[static_cast<size_t>(i)] > 127 || K.k[static_cast<size_t>(i)] != out.at<uchar>(0, i))
      return;
  }
  if (sum != 256)
    return;
  // Binary blobs, a grey ramp and noise, touching the borders: every pixel must agree with OpenCV's blur.
  cv::Mat test(45, 70, CV_8UC1);
  cv::RNG rng(16);
  rng.fill(test, cv::RNG::UNIFORM, 0, 256);
  cv::Mat bin = test(cv::Rect(0, 0, 35, 45));
  cv::threshold(bin, bin, 128, 255, cv::THRESH_BINARY);
  for (int x = 35; x < 50; ++x)
    test.col(x).setTo(x * 5);
  cv::Mat blurred;
  cv::GaussianBlur(test, blurred, cv::Size(K.w, K.w), K.sigma, K.sigma, kBorder);
  for (int y = 0; y < test.rows; ++y)
    for (int x = 0; x < test.cols; ++x)
      if (blurAt(test, y, x, K.k.data(), h) != blurred.at<uchar>(y, x))
        return;
  K.exact = true;
}

const Kernel& kernel(int w, double sigma)
{
  thread_local Kernel K;
  if (K.w != w || K.sigma != sigma)
  {
    K.w = w;
    K.sigma = sigma;
    probe(K);
  }
  return K;
}

std::uint64_t load8(const uchar* p)
{
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}

void store8(uchar* p, std::uint64_t v)
{
  std::memcpy(p, &v, 8);
}

// Seeds: seed row r marks the columns of the centres, in rows r - h .. r + h, whose window holds a change in
// row r (between two columns) or between rows r - 1 and r (a superset by one row for the latter; a superset is
// harmless: a uniform window blurred exactly is still its pixel). Outside the image is 0.
void markSeeds(uchar* seed, int cols, int x0, int x1)
{
  x0 = std::max(x0, 0);
  x1 = std::min(x1, cols - 1);
  if (x0 <= x1)
    std::memset(seed + x0, 1, static_cast<size_t>(x1 - x0 + 1));
}

// First and last differing byte of two different words (little endian: byte i = bits 8i .. 8i + 7).
void byteSpan(std::uint64_t diff, int& lo, int& hi)
{
  lo = __builtin_ctzll(diff) / 8;
  hi = 7 - __builtin_clzll(diff) / 8;
}

void seedRowChanges(const uchar* row, int cols, int h, uchar* seed)
{
  if (row[0] != 0)
    markSeeds(seed, cols, -h, h - 1);  // between outside and column 0
  int x = 0;
  for (; x + 9 <= cols; x += 8)
    if (const std::uint64_t d = load8(row + x) ^ load8(row + x + 1))
    {
      int lo, hi;
      byteSpan(d, lo, hi);  // changes between x + lo .. x + hi and the column after each
      markSeeds(seed, cols, x + lo + 1 - h, x + hi + h);
    }
  for (; x + 1 < cols; ++x)
    if (row[x] != row[x + 1])
      markSeeds(seed, cols, x + 1 - h, x + h);
  if (row[cols - 1] != 0)
    markSeeds(seed, cols, cols - h, cols + h - 1);
}

// Columns where rows `above` and `below` differ (null = a row of zeros), spread by h either side.
void seedColumnChanges(const uchar* above, const uchar* below, int cols, int h, uchar* seed)
{
  int x = 0;
  const auto spread = [&](std::uint64_t d) {
    int lo, hi;
    byteSpan(d, lo, hi);
    markSeeds(seed, cols, x + lo - h, x + hi + h);
  };
  if (above && below)
  {
    for (; x + 8 <= cols; x += 8)
      if (const std::uint64_t d = load8(above + x) ^ load8(below + x))
        spread(d);
  }
  else
  {
    const uchar* a = above ? above : below;
    for (; x + 8 <= cols; x += 8)
      if (const std::uint64_t d = load8(a + x))
        spread(d);
  }
  for (; x < cols; ++x)
    if ((above ? above[x] : 0) != (below ? below[x] : 0))
      markSeeds(seed, cols, x - h, x + h);
}

// The column sums V[c] = sum_j k_j p(y + j, c) for c in [c0, c1] (0 outside the image), exact in 16 bits
// (at most 255 * 256).
void columnSums(const uchar* const* rows, const int* weights, int n, int cols, int c0, int c1, std::uint16_t* V,
                const void* weight_vectors)
{
  int c = c0;
  for (; c < 0 && c <= c1; ++c)
    V[c] = 0;
#ifdef __SSE2__
  const __m128i zero = _mm_setzero_si128();
  const __m128i* wv = static_cast<const __m128i*>(weight_vectors);
  for (; c <= c1 && c + 8 <= cols; c += 8)  // may run up to 7 columns past c1 (still inside the image)
  {
    __m128i acc = zero;
    for (int j = 0; j < n; ++j)
    {
      const __m128i p = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(rows[j] + c)), zero);
      acc = _mm_add_epi16(acc, _mm_mullo_epi16(p, wv[j]));
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(V + c), acc);
  }
#endif
  for (; c <= c1 && c < cols; ++c)
  {
    int v = 0;
    for (int j = 0; j < n; ++j)
      v += weights[j] * rows[j][c];
    V[c] = static_cast<std::uint16_t>(v);
  }
  for (; c <= c1; ++c)
    V[c] = 0;
}

// out[c] for c in [x0, x1]: the row pass over the column sums, rounded as OpenCV, then the threshold.
void rowPass(const std::uint16_t* V, const int* k, int h, int t, int x0, int x1, uchar* out, const void* kernel_vectors)
{
  int c = x0;
#ifdef __SSE2__
  const __m128i round = _mm_set1_epi32(1 << 15), limit = _mm_set1_epi32(t);
  for (; c + 8 <= x1 + 1; c += 8)
  {
    __m128i lo = _mm_setzero_si128(), hi = lo;
    for (int i = -h; i <= h; ++i)
    {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(V + c + i));
      const __m128i w = static_cast<const __m128i*>(kernel_vectors)[h + i];
      const __m128i pl = _mm_mullo_epi16(v, w), ph = _mm_mulhi_epu16(v, w);
      lo = _mm_add_epi32(lo, _mm_unpacklo_epi16(pl, ph));
      hi = _mm_add_epi32(hi, _mm_unpackhi_epi16(pl, ph));
    }
    lo = _mm_cmpgt_epi32(_mm_srli_epi32(_mm_add_epi32(lo, round), 16), limit);
    hi = _mm_cmpgt_epi32(_mm_srli_epi32(_mm_add_epi32(hi, round), 16), limit);
    const __m128i bytes = _mm_packs_epi16(_mm_packs_epi32(lo, hi), _mm_setzero_si128());  // 0 or -1 = 255
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + c), bytes);
  }
#endif
  for (; c <= x1; ++c)
  {
    int g = 0;
    for (int i = -h; i <= h; ++i)
      g += k[h + i] * V[c + i];
    out[c] = ((g + (1 << 15)) >> 16) > t ? 255 : 0;
  }
}

// band += seed (or -=), bytewise; counts stay in 0 .. 2h + 1, so no carry or borrow crosses a byte.
void addRow(uchar* band, const uchar* seed, int padded, bool remove)
{
  int x = 0;
#ifdef __SSE2__
  for (; x + 16 <= padded; x += 16)
  {
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(band + x));
    const __m128i s = _mm_loadu_si128(reinterpret_cast<const __m128i*>(seed + x));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(band + x), remove ? _mm_sub_epi8(b, s) : _mm_add_epi8(b, s));
  }
#endif
  for (; x < padded; x += 8)
    store8(band + x, remove ? load8(band + x) - load8(seed + x) : load8(band + x) + load8(seed + x));
}

// One row of centres: the exact blur of its runs of band pixels, column sums first (exact integers: the order
// of the two passes does not change the sum).
void blurRuns(const cv::Mat& src, int y, const uchar* band, int padded, const int* k, const void* kv, int h, int t,
              uchar* out, std::uint16_t* column)
{
  const int cols = src.cols;
  const uchar* rows[64];
  int weights[64];
#ifdef __SSE2__
  __m128i weight_vectors[64];
  const __m128i* kernel_vectors = static_cast<const __m128i*>(kv);
#else
  int* weight_vectors = weights;
  const void* kernel_vectors = kv;
#endif
  int n = 0;
  for (int j = -h; j <= h; ++j)
    if (y + j >= 0 && y + j < src.rows)
    {
      rows[n] = src.ptr<uchar>(y + j);
#ifdef __SSE2__
      weight_vectors[n] = kernel_vectors[h + j];
#endif
      weights[n++] = k[h + j];
    }
  std::uint16_t* V = column + h;  // V[c] for c in [-h, cols + h)
  // Whole words of the band (padded to 8 columns, zero past `cols`): a run of non-zero words is blurred at
  // once, 8 columns a step; blurring a few uniform pixels too gives their own value.
  for (int x = 0; x < padded;)
  {
    if (load8(band + x) == 0)
    {
      x += 8;
      continue;
    }
    int xe = x + 8;
    while (xe < padded && load8(band + xe) != 0)
      xe += 8;
    const int x1 = std::min(xe, cols) - 1;
    columnSums(rows, weights, n, cols, x - h, x1 + h, V, weight_vectors);
    rowPass(V, k, h, t, x, x1, out, kernel_vectors);
    x = xe;
  }
}

// A 0/255 image: with b = p / 255 the blur is (255 S + 2^15) >> 16, S = sum_j k_j sum_i k_i b(y + j, x + i) <= 2^16,
// so blur > t exactly when S >= the smallest S that rounds above t. Column sums of b are at most 256 and each
// k_i (C[x - i] + C[x + i]) at most 127 * 512: 16-bit lanes, the row sum saturating at 2^16 - 1 (no t below 255
// needs more).
int binaryLimit(int t)
{
  int s = ((t + 1) * 65536 - 32768) / 255;
  while (s > 0 && ((255 * (s - 1) + 32768) >> 16) > t)
    --s;
  while (((255 * s + 32768) >> 16) <= t)
    ++s;
  return s;
}

// C[c] = sum_j k_j b(y + j, c) for c in [c0, c1] inside the image (rows: the window's rows, a row of zeros
// outside the image). N > 0: n is N (the loops unroll).
template <int N>
void binaryColumnSums(const uchar* const* rows, const int* weights, int n_rt, int c0, int c1, std::uint16_t* C)
{
  const int n = N > 0 ? N : n_rt;
  int c = c0;
#ifdef __SSE2__
  __m128i kb[64];
  for (int j = 0; j < n; ++j)
    kb[j] = _mm_set1_epi8(static_cast<char>(weights[j]));  // p & k_j = k_j b (p 0 or 255, k_j < 128)
  const __m128i zero = _mm_setzero_si128();
  const auto step = [&](int x) {
    __m128i lo = zero, hi = zero;
    for (int j = 0; j < n; ++j)
    {
      const __m128i v = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[j] + x)), kb[j]);
      lo = _mm_add_epi16(lo, _mm_unpacklo_epi8(v, zero));
      hi = _mm_add_epi16(hi, _mm_unpackhi_epi8(v, zero));
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(C + x), lo);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(C + x + 8), hi);
  };
  for (; c + 16 <= c1 + 1; c += 16)
    step(c);
  if (c <= c1 && c1 - c0 >= 15)  // the rest as one step that overlaps the last (the same sums again)
  {
    step(c1 - 15);
    c = c1 + 1;
  }
#endif
  for (; c <= c1; ++c)
  {
    int v = 0;
    for (int j = 0; j < n; ++j)
      v += weights[j] & rows[j][c];
    C[c] = static_cast<std::uint16_t>(v);
  }
}

// out[x] for x in [x0, x1]: S from the column sums (symmetric kernel), 255 where S >= limit. H > 0: h is H.
template <int H>
void binaryRowPass(const std::uint16_t* C, const int* k, int h_rt, int limit, int x0, int x1, uchar* out)
{
  const int h = H > 0 ? H : h_rt;
  int x = x0;
#ifdef __SSE2__
  __m128i kv[32];
  for (int i = 0; i <= h; ++i)
    kv[i] = _mm_set1_epi16(static_cast<short>(k[h + i]));
  const __m128i lim = _mm_set1_epi16(static_cast<short>(std::min(limit, 65535))), zero = _mm_setzero_si128();
  const auto step = [&](int c) {
    __m128i s = _mm_mullo_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(C + c)), kv[0]);
    for (int i = 1; i <= h; ++i)
    {
      const __m128i pair = _mm_add_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(C + c - i)),
                                         _mm_loadu_si128(reinterpret_cast<const __m128i*>(C + c + i)));
      s = _mm_adds_epu16(s, _mm_mullo_epi16(pair, kv[i]));
    }
    const __m128i yes = _mm_cmpeq_epi16(_mm_subs_epu16(lim, s), zero);  // s >= limit
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + c), _mm_packs_epi16(yes, zero));
  };
  for (; x + 8 <= x1 + 1; x += 8)
    step(x);
  if (x <= x1 && x1 - x0 >= 7)  // overlapping the last step (the same bytes again)
  {
    step(x1 - 7);
    x = x1 + 1;
  }
#endif
  for (; x <= x1; ++x)
  {
    int s = k[h] * C[x];
    for (int i = 1; i <= h; ++i)
      s += k[h + i] * (C[x - i] + C[x + i]);
    out[x] = s >= limit ? 255 : 0;
  }
}

// Per row the columns of its first and last non-zero pixel (first > last: none).
// Eight bytes a step; in the first non-zero word the byte is found from its lowest (highest) set bit.
void nonZeroSpan(const uchar* row, int cols, int& first, int& last)
{
  first = 0;
  bool found = false;
  for (; first + 8 <= cols; first += 8)
    if (const std::uint64_t v = load8(row + first))
    {
      first += __builtin_ctzll(v) >> 3;  // little-endian: byte i is bits 8i .. 8i + 7
      found = true;
      break;
    }
  while (!found && first < cols && row[first] == 0)
    ++first;
  last = first == cols ? -1 : cols - 1;
  found = false;
  for (; last >= first + 8; last -= 8)
    if (const std::uint64_t v = load8(row + last - 7))
    {
      last += ((63 - __builtin_clzll(v)) >> 3) - 7;
      found = true;
      break;
    }
  while (!found && last >= first && row[last] == 0)
    --last;
}
}  // namespace

bool gaussianThresholdIsExact(int w, double sigma)
{
  return kernel(w, sigma).exact;
}

void gaussianThreshold(const cv::Mat& src, cv::Mat& dst, int w, double sigma, int t, cv::Mat& mask)
{
  CV_Assert(src.type() == CV_8UC1 && dst.type() == CV_8UC1 && src.size() == dst.size() && src.data != dst.data);
  const Kernel& K = kernel(w, sigma);
  if (!K.exact || src.empty())
  {
    cv::GaussianBlur(src, dst, cv::Size(w, w), sigma, sigma, kBorder);
    cv::threshold(dst, dst, t, 255, cv::THRESH_BINARY);
    return;
  }
  const int h = w / 2, rows = src.rows, cols = src.cols;
  cv::threshold(src, dst, t, 255, cv::THRESH_BINARY);  // the value of every uniform window
  // The mask's rows 0 .. rows - 1: seeds; row `rows`: the band of the current centre row, as counts of the
  // seeds of rows y - h .. y + h (bytes <= 2h + 1, added and removed as whole words: no carry between bytes).
  const int padded = (cols + 7) / 8 * 8;
  if (mask.rows < rows + 1 || mask.cols < padded)
    mask.create(std::max(mask.rows, rows + 1), std::max(mask.cols, padded), CV_8UC1);
  cv::Mat seeds = mask(cv::Rect(0, 0, padded, rows + 1));
  seeds.setTo(0);
  for (int r = 0; r < rows; ++r)
  {
    uchar* seed = seeds.ptr<uchar>(r);
    seedRowChanges(src.ptr<uchar>(r), cols, h, seed);
    seedColumnChanges(r > 0 ? src.ptr<uchar>(r - 1) : nullptr, src.ptr<uchar>(r), cols, h, seed);
    if (r == rows - 1)
      seedColumnChanges(src.ptr<uchar>(r), nullptr, cols, h, seed);
  }
  uchar* band = seeds.ptr<uchar>(rows);
  thread_local std::vector<std::uint16_t> column;
  column.resize(static_cast<size_t>(cols + 2 * h));
#ifdef __SSE2__
  __m128i kernel_vectors[64];
  for (int i = 0; i < w; ++i)
    kernel_vectors[i] = _mm_set1_epi16(static_cast<short>(K.k[static_cast<size_t>(i)]));
#else
  const void* kernel_vectors = nullptr;
#endif
  for (int r = 0; r < std::min(h, rows); ++r)  // the seeds of rows -h .. h - 1 for centre row 0
    addRow(band, seeds.ptr<uchar>(r), padded, false);
  for (int y = 0; y < rows; ++y)
  {
    if (y + h < rows)
      addRow(band, seeds.ptr<uchar>(y + h), padded, false);
    if (y - h - 1 >= 0)
      addRow(band, seeds.ptr<uchar>(y - h - 1), padded, true);
    blurRuns(src, y, band, padded, K.k.data(), kernel_vectors, h, t, dst.ptr<uchar>(y), column.data());
  }
}

bool gaussianThresholdZeroOr255(const cv::Mat& src, cv::Mat& dst, int w, double sigma, int t)
{
  CV_Assert(src.type() == CV_8UC1 && dst.type() == CV_8UC1 && src.size() == dst.size() && src.data != dst.data);
  const Kernel& K = kernel(w, sigma);
  if (!K.exact || t < 0 || t > 254 || src.empty())
    return false;
  const int h = w / 2, rows = src.rows, cols = src.cols, limit = binaryLimit(t);
  thread_local std::vector<int> span;  // first, last non-zero column of each row
  thread_local std::vector<std::uint16_t> column;
  span.resize(2 * static_cast<size_t>(rows));
  for (int r = 0; r < rows; ++r)
    nonZeroSpan(src.ptr<uchar>(r), cols, span[2 * r], span[2 * r + 1]);
  column.assign(static_cast<size_t>(cols + 2 * h + 16), 0);
  std::uint16_t* C = column.data() + h;  // C[c] for c in [-h, cols + h); 0 outside the image
  const bool avx2 = depth_detail::avx2Available();
  thread_local std::vector<uchar> zeros;  // the window's rows outside the image
  zeros.assign(static_cast<size_t>(cols), 0);
  const uchar* window[64];
  for (int y = 0; y < rows; ++y)
  {
    uchar* out = dst.ptr<uchar>(y);
    int lo = cols, hi = -1;
    for (int j = -h; j <= h; ++j)
    {
      const bool inside = y + j >= 0 && y + j < rows;
      window[h + j] = inside ? src.ptr<uchar>(y + j) : zeros.data();
      if (inside)
      {
        lo = std::min(lo, span[2 * (y + j)]);
        hi = std::max(hi, span[2 * (y + j) + 1]);
      }
    }
    // Outside [lo - h, hi + h] the window holds no figure pixel: 0.
    const int x0 = std::max(lo - h, 0), x1 = std::min(hi + h, cols - 1);
    if (x0 > x1)
    {
      std::memset(out, 0, static_cast<size_t>(cols));
      continue;
    }
    std::memset(out, 0, static_cast<size_t>(x0));
    std::memset(out + x1 + 1, 0, static_cast<size_t>(cols - 1 - x1));
    const int c0 = std::max(x0 - h, 0), c1 = std::min(x1 + h, cols - 1);
    if (h == 3 && avx2 && gaussian_detail::binaryRow7Avx2(window, K.k.data(), limit, c0, c1, x0, x1, C, out))
      continue;
    if (h == 3)  // the pipeline's kernel (sigma 1.2 .. 1.59)
    {
      binaryColumnSums<7>(window, K.k.data(), w, c0, c1, C);  // outside the image C stays 0
      binaryRowPass<3>(C, K.k.data(), h, limit, x0, x1, out);
    }
    else
    {
      binaryColumnSums<0>(window, K.k.data(), w, c0, c1, C);
      binaryRowPass<0>(C, K.k.data(), h, limit, x0, x1, out);
    }
  }
  return true;
}

}  // namespace torso_tracker
