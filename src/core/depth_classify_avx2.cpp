// AVX2 kernels of the depth front end's classification (compiled with -mavx2, without FMA so that every
// float operation rounds as in the scalar rules; chosen at run time: see depth_classify.hpp).
#include "depth_classify.hpp"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace torso_tracker
{
namespace depth_detail
{
#if defined(__AVX2__)
namespace
{
struct Lanes
{
  __m256 lo, hi, a, b, rate, sign, unknown_fg, init, scale;
};

inline __m256 metres(const uint16_t* in, const Lanes& k)
{
  const __m256i wide = _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in)));
  return _mm256_mul_ps(_mm256_cvtepi32_ps(wide), k.scale);
}
inline __m256 metres(const float* in, const Lanes& k)
{
  const __m256 z = _mm256_mul_ps(_mm256_loadu_ps(in), k.scale);
  const __m256 ok = _mm256_and_ps(_mm256_cmp_ps(z, _mm256_setzero_ps(), _CMP_GT_OQ),
                                  _mm256_cmp_ps(z, _mm256_set1_ps(1e6f), _CMP_LT_OQ));  // false for NaN
  return _mm256_and_ps(z, ok);
}

// 8 pixels: the foreground lanes (all bits set), the valid lanes in *valid; updates bg[0..7].
inline __m256 classify8(__m256 z, float* bg_row, const Lanes& k, __m256* valid)
{
  const __m256 zero = _mm256_setzero_ps();
  __m256 bg = _mm256_loadu_ps(bg_row);
  const __m256 margin = _mm256_add_ps(k.a, _mm256_mul_ps(_mm256_mul_ps(k.b, z), z));
  const __m256 d = _mm256_sub_ps(z, bg);
  const __m256 known = _mm256_cmp_ps(bg, zero, _CMP_GT_OQ);
  const __m256 closer = _mm256_cmp_ps(d, _mm256_xor_ps(margin, k.sign), _CMP_LT_OQ);  // bg - z > margin
  const __m256 in_range = _mm256_and_ps(_mm256_cmp_ps(z, k.lo, _CMP_GE_OQ), _mm256_cmp_ps(z, k.hi, _CMP_LE_OQ));
  const __m256 fg =
      _mm256_and_ps(in_range, _mm256_or_ps(_mm256_and_ps(known, closer), _mm256_andnot_ps(known, k.unknown_fg)));
  *valid = _mm256_cmp_ps(z, zero, _CMP_GT_OQ);
  const __m256 follow = _mm256_andnot_ps(closer, _mm256_and_ps(*valid, known));
  const __m256 revealed = _mm256_and_ps(_mm256_and_ps(follow, _mm256_cmp_ps(d, margin, _CMP_GT_OQ)), k.init);
  bg = _mm256_blendv_ps(bg, _mm256_add_ps(bg, _mm256_mul_ps(k.rate, d)), follow);
  _mm256_storeu_ps(bg_row, _mm256_blendv_ps(bg, z, revealed));
  return fg;
}

// 4 x 8 lane masks -> 32 bytes (0 / 255) in pixel order.
inline __m256i packMasks(const __m256 m[4])
{
  const __m256i p01 = _mm256_packs_epi32(_mm256_castps_si256(m[0]), _mm256_castps_si256(m[1]));
  const __m256i p23 = _mm256_packs_epi32(_mm256_castps_si256(m[2]), _mm256_castps_si256(m[3]));
  return _mm256_permutevar8x32_epi32(_mm256_packs_epi16(p01, p23), _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7));
}

template <typename T>
int classifyRow(const T* in, float* bg, uint8_t* out, uint8_t* hole, int n, float scale, const ClassifyConstants& c)
{
  const Lanes k{_mm256_set1_ps(c.lo),
                _mm256_set1_ps(c.hi),
                _mm256_set1_ps(c.a),
                _mm256_set1_ps(c.b),
                _mm256_set1_ps(c.rate),
                _mm256_set1_ps(-0.0f),
                _mm256_castsi256_ps(_mm256_set1_epi32(c.unknown_fg ? -1 : 0)),
                _mm256_castsi256_ps(_mm256_set1_epi32(c.initialised ? -1 : 0)),
                _mm256_set1_ps(scale)};
  int i = 0;
  for (; i + 32 <= n; i += 32)
  {
    __m256 fg[4], valid[4];
    for (int j = 0; j < 4; ++j)
      fg[j] = classify8(metres(in + i + 8 * j, k), bg + i + 8 * j, k, &valid[j]);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), packMasks(fg));
    if (hole)
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(hole + i),
                          _mm256_xor_si256(packMasks(valid), _mm256_set1_epi32(-1)));
  }
  return i;
}
}  // namespace

bool avx2Available()
{
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
}

int classifyRowAvx2(const uint16_t* in, float* bg, uint8_t* out, uint8_t* hole, int n, float scale,
                    const ClassifyConstants& k)
{
  return classifyRow(in, bg, out, hole, n, scale, k);
}

int classifyRowAvx2(const float* in, float* bg, uint8_t* out, uint8_t* hole, int n, float scale,
                    const ClassifyConstants& k)
{
  return classifyRow(in, bg, out, hole, n, scale, k);
}

int packRowAvx2(const uint8_t* mask, uint64_t* bits, int n)
{
  int c = 0;
  for (; c + 32 <= n; c += 32)
  {
    const __m256i zero = _mm256_cmpeq_epi8(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(mask + c)),
                                           _mm256_setzero_si256());
    const uint32_t set = ~static_cast<uint32_t>(_mm256_movemask_epi8(zero));
    bits[c / 64] |= static_cast<uint64_t>(set) << (c % 64);
  }
  return c;
}

int unpackRowAvx2(const uint64_t* bits, uint8_t* mask, int n)
{
  // Byte i of the 32 gets byte i / 8 of the 32 bits, then its bit i % 8 selects 255 or 0.
  const __m256i spread = _mm256_setr_epi8(0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1,  //
                                          2, 2, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3);
  const __m256i select = _mm256_set1_epi64x(static_cast<int64_t>(0x8040201008040201ull));
  int c = 0;
  for (; c + 32 <= n; c += 32)
  {
    const uint32_t v = static_cast<uint32_t>(bits[c / 64] >> (c % 64));
    const __m256i bytes = _mm256_shuffle_epi8(_mm256_set1_epi32(static_cast<int>(v)), spread);
    const __m256i out = _mm256_cmpeq_epi8(_mm256_and_si256(bytes, select), select);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(mask + c), out);
  }
  return c;
}
#else
int packRowAvx2(const uint8_t*, uint64_t*, int)
{
  return 0;
}
int unpackRowAvx2(const uint64_t*, uint8_t*, int)
{
  return 0;
}
bool avx2Available()
{
  return false;
}
int classifyRowAvx2(const uint16_t*, float*, uint8_t*, uint8_t*, int, float, const ClassifyConstants&)
{
  return 0;
}
int classifyRowAvx2(const float*, float*, uint8_t*, uint8_t*, int, float, const ClassifyConstants&)
{
  return 0;
}
#endif
}  // namespace depth_detail
}  // namespace torso_tracker
