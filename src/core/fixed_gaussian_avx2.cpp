// The binary Gaussian's 7x7 row with AVX2 (CMakeLists.txt gives this file -mavx2); chosen at run time.
#include "fixed_gaussian_avx2.hpp"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace torso_tracker
{
namespace gaussian_detail
{
#if defined(__AVX2__)
namespace
{
// 16 steps over [a, b] (b - a >= 15), the last one moved back to end at b (it recomputes the same values).
template <class Step>
void steps16(int a, int b, const Step& step)
{
  int x = a;
  for (; x + 16 <= b + 1; x += 16)
    step(x);
  if (x <= b)
    step(b - 15);
}
}  // namespace

bool binaryRow7Avx2(const uchar* const* rows, const int* k, int limit, int c0, int c1, int x0, int x1,
                    std::uint16_t* C, uchar* out)
{
  if (c1 - c0 < 15 || x1 - x0 < 15)
    return false;
  __m256i kw[7];
  for (int j = 0; j < 7; ++j)
    kw[j] = _mm256_set1_epi16(static_cast<short>(k[j]));
  steps16(c0, c1, [&](int c) {
    __m256i acc = _mm256_setzero_si256();
    for (int j = 0; j < 7; ++j)  // p & k_j = k_j b for p 0 or 255
    {
      const __m256i p = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[j] + c)));
      acc = _mm256_add_epi16(acc, _mm256_and_si256(p, kw[j]));
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(C + c), acc);
  });
  const __m256i lim = _mm256_set1_epi16(static_cast<short>(limit)), zero = _mm256_setzero_si256();
  steps16(x0, x1, [&](int x) {
    const auto at = [&](int i) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(C + x + i)); };
    __m256i s = _mm256_mullo_epi16(at(0), kw[3]);
    for (int i = 1; i <= 3; ++i)
      s = _mm256_adds_epu16(s, _mm256_mullo_epi16(_mm256_add_epi16(at(-i), at(i)), kw[3 + i]));
    const __m256i yes = _mm256_cmpeq_epi16(_mm256_subs_epu16(lim, s), zero);  // s >= limit
    const __m128i bytes = _mm_packs_epi16(_mm256_castsi256_si128(yes), _mm256_extracti128_si256(yes, 1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + x), bytes);
  });
  return true;
}
#else
bool binaryRow7Avx2(const uchar* const*, const int*, int, int, int, int, int, std::uint16_t*, uchar*)
{
  return false;
}
#endif
}  // namespace gaussian_detail
}  // namespace torso_tracker
