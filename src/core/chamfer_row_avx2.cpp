// The inscribed ball's row step compiled with -mavx2 (CMakeLists.txt); chosen at run time.
#include "chamfer_row.hpp"

#include <cstdint>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace torso_tracker
{
namespace chamfer_detail
{
#if defined(__AVX2__)
namespace
{
// rowNeighbours' minimum at the 8 columns from x.
inline __m256i neighbours8(const int* n1, const int* n2, int x, const __m256i lng, const __m256i diag, const __m256i hv)
{
  const auto at = [](const int* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); };
  const __m256i a = _mm256_add_epi32(_mm256_min_epi32(at(n2 + x - 1), at(n2 + x + 1)), lng);
  const __m256i b = _mm256_add_epi32(_mm256_min_epi32(at(n1 + x - 2), at(n1 + x + 2)), lng);
  const __m256i c = _mm256_add_epi32(_mm256_min_epi32(at(n1 + x - 1), at(n1 + x + 1)), diag);
  const __m256i d = _mm256_add_epi32(at(n1 + x), hv);
  return _mm256_min_epi32(_mm256_min_epi32(a, b), _mm256_min_epi32(c, d));
}

// Lane l: the minimum of lanes 0..l (up) or l..7 (down); INT_MAX shifted in.
inline __m256i prefixMinUp(__m256i t)
{
  const __m256i inf = _mm256_set1_epi32(0x7fffffff);
  t = _mm256_min_epi32(t, _mm256_blend_epi32(_mm256_permutevar8x32_epi32(t, _mm256_setr_epi32(0, 0, 1, 2, 3, 4, 5, 6)), inf, 0x01));
  t = _mm256_min_epi32(t, _mm256_blend_epi32(_mm256_permutevar8x32_epi32(t, _mm256_setr_epi32(0, 0, 0, 1, 2, 3, 4, 5)), inf, 0x03));
  return _mm256_min_epi32(t, _mm256_blend_epi32(_mm256_permutevar8x32_epi32(t, _mm256_setr_epi32(0, 0, 0, 0, 0, 1, 2, 3)), inf, 0x0f));
}
inline __m256i prefixMinDown(__m256i t)
{
  const __m256i inf = _mm256_set1_epi32(0x7fffffff);
  t = _mm256_min_epi32(t, _mm256_blend_epi32(_mm256_permutevar8x32_epi32(t, _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 7)), inf, 0x80));
  t = _mm256_min_epi32(t, _mm256_blend_epi32(_mm256_permutevar8x32_epi32(t, _mm256_setr_epi32(2, 3, 4, 5, 6, 7, 7, 7)), inf, 0xc0));
  return _mm256_min_epi32(t, _mm256_blend_epi32(_mm256_permutevar8x32_epi32(t, _mm256_setr_epi32(4, 5, 6, 7, 7, 7, 7, 7)), inf, 0xf0));
}
}  // namespace
#endif

bool forwardRowAvx2(const unsigned char* mask, int* r, int step, int n, int far, const Weights& w)
{
#if defined(__AVX2__)
  const int* n1 = r - step;
  const int* n2 = r - 2 * step;
  const __m256i lng = _mm256_set1_epi32(w.lng), diag = _mm256_set1_epi32(w.diag), hv = _mm256_set1_epi32(w.hv);
  const __m256i far8 = _mm256_set1_epi32(far), zero = _mm256_setzero_si256();
  const __m256i lane_hv = _mm256_mullo_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), hv);  // l hv
  const __m256i lane_hv1 = _mm256_add_epi32(lane_hv, hv);                                    // (l + 1) hv
  __m256i carry = _mm256_set1_epi32(r[-1]);
  int x = 0;
  for (; x + 8 <= n; x += 8)
  {
    const __m128i bytes = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(mask + x));
    const __m256i is_zero = _mm256_cmpeq_epi32(_mm256_cvtepu8_epi32(bytes), zero);
    const __m256i v = _mm256_min_epi32(_mm256_andnot_si256(is_zero, far8), neighbours8(n1, n2, x, lng, diag, hv));
    const __m256i p = prefixMinUp(_mm256_sub_epi32(v, lane_hv));
    const __m256i out = _mm256_min_epi32(_mm256_add_epi32(p, lane_hv), _mm256_add_epi32(carry, lane_hv1));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(r + x), out);
    carry = _mm256_permutevar8x32_epi32(out, _mm256_set1_epi32(7));
  }
  if (x < n)
  {
    // The last 1-7 columns as one block: its lanes past n read the buffer beyond the span (the rows' borders,
    // the next row's first ints: inside the buffer), which only lanes past n depend on (the prefix runs upwards);
    // those lanes are not stored. The mask's bytes are copied, not read past its row.
    const int rem = n - x;
    uint64_t bytes = 0;
    for (int k = 0; k < rem; ++k)
      bytes |= static_cast<uint64_t>(mask[x + k]) << (8 * k);
    const __m256i is_zero =
        _mm256_cmpeq_epi32(_mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(bytes))), zero);
    const __m256i v = _mm256_min_epi32(_mm256_andnot_si256(is_zero, far8), neighbours8(n1, n2, x, lng, diag, hv));
    const __m256i p = prefixMinUp(_mm256_sub_epi32(v, lane_hv));
    const __m256i out = _mm256_min_epi32(_mm256_add_epi32(p, lane_hv), _mm256_add_epi32(carry, lane_hv1));
    const __m256i keep = _mm256_cmpgt_epi32(_mm256_set1_epi32(rem), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    _mm256_maskstore_epi32(r + x, keep, out);
  }
  return true;
#else
  (void)mask, (void)r, (void)step, (void)n, (void)far, (void)w;
  return false;
#endif
}

bool backwardRowAvx2(int* r, int step, int n, const Weights& w, int* row_max)
{
#if defined(__AVX2__)
  const int* n1 = r + step;
  const int* n2 = r + 2 * step;
  const __m256i lng = _mm256_set1_epi32(w.lng), diag = _mm256_set1_epi32(w.diag), hv = _mm256_set1_epi32(w.hv);
  const __m256i lane_hv = _mm256_mullo_epi32(_mm256_setr_epi32(7, 6, 5, 4, 3, 2, 1, 0), hv);  // (7 - l) hv
  const __m256i lane_hv1 = _mm256_add_epi32(lane_hv, hv);                                    // (8 - l) hv
  __m256i carry = _mm256_set1_epi32(r[n]);
  __m256i best = _mm256_set1_epi32(-1);
  int x = n;
  for (; x >= 8; x -= 8)
  {
    const int at = x - 8;
    const __m256i cur = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r + at));
    const __m256i v = _mm256_min_epi32(cur, neighbours8(n1, n2, at, lng, diag, hv));
    const __m256i p = prefixMinDown(_mm256_sub_epi32(v, lane_hv));
    const __m256i out = _mm256_min_epi32(_mm256_add_epi32(p, lane_hv), _mm256_add_epi32(carry, lane_hv1));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(r + at), out);
    best = _mm256_max_epi32(best, out);
    carry = _mm256_permutevar8x32_epi32(out, _mm256_setzero_si256());
  }
  if (x > 0)
  {
    // The first 1-7 columns as the block ending at x: its lanes before the span read the buffer there (inside
    // it), which only those lanes depend on (the suffix runs downwards); they are neither stored nor in the max.
    const int at = x - 8;
    const __m256i keep = _mm256_cmpgt_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), _mm256_set1_epi32(-at - 1));
    const __m256i cur = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r + at));
    const __m256i v = _mm256_min_epi32(cur, neighbours8(n1, n2, at, lng, diag, hv));
    const __m256i p = prefixMinDown(_mm256_sub_epi32(v, lane_hv));
    const __m256i out = _mm256_min_epi32(_mm256_add_epi32(p, lane_hv), _mm256_add_epi32(carry, lane_hv1));
    _mm256_maskstore_epi32(r + at, keep, out);
    best = _mm256_max_epi32(best, _mm256_blendv_epi8(_mm256_set1_epi32(-1), out, keep));
  }
  __m128i h = _mm_max_epi32(_mm256_castsi256_si128(best), _mm256_extracti128_si256(best, 1));
  h = _mm_max_epi32(h, _mm_shuffle_epi32(h, 0x4e));
  h = _mm_max_epi32(h, _mm_shuffle_epi32(h, 0xb1));
  *row_max = _mm_cvtsi128_si32(h);
  return true;
#else
  (void)r, (void)step, (void)n, (void)w, (void)row_max;
  return false;
#endif
}
}  // namespace chamfer_detail
}  // namespace torso_tracker
