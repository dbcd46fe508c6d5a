// gaussianThresholdZeroOr255's row of the 7x7 kernel built with AVX2 (private to src/core: fixed_gaussian.cpp
// and fixed_gaussian_avx2.cpp, which alone gets -mavx2).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace torso_tracker
{
namespace gaussian_detail
{
/// One output row, 16 pixels a step: the column sums C[c] = sum_j k_j (rows[j][c] & k_j) for c in [c0, c1]
/// (seven rows, a row of zeros outside the image), then out[x] = 255 where sum_i k_i C[x + i] >= limit for
/// x in [x0, x1] (C is 0 outside the image). The same integers as the SSE2 passes. False, nothing done, in a
/// build without AVX2 or when a range is under 16 pixels; call only when depth_detail::avx2Available().
bool binaryRow7Avx2(const uchar* const* rows, const int* k, int limit, int c0, int c1, int x0, int x1,
                    std::uint16_t* C, uchar* out);
}  // namespace gaussian_detail
}  // namespace torso_tracker
