// The inscribed ball's chamfer step over one row (private to src/core: inscribed_ball.cpp and its AVX2 build).
#pragma once

#include <algorithm>

namespace torso_tracker
{
namespace chamfer_detail
{
/// OpenCV's DIST_L2 / DIST_MASK_5 weights in its 16.16 fixed point.
struct Weights
{
  int hv, diag, lng;
};

namespace
{
// The 5x5 mask's neighbours in the rows n1 (next to the pixel's row) and n2 (two away), at each column x:
// min(n2[x -+ 1] + long, n1[x -+ 2] + long, n1[x -+ 1] + diagonal, n1[x] + straight). No dependency between
// columns, so the compiler vectorises it. Internal linkage: each build (baseline, AVX2) keeps its own.
inline void rowNeighbours(const int* n1, const int* n2, int* out, int width, const Weights& w)
{
  for (int x = 0; x < width; ++x)
  {
    const int a = std::min(n2[x - 1], n2[x + 1]) + w.lng, b = std::min(n1[x - 2], n1[x + 2]) + w.lng;
    const int c = std::min(n1[x - 1], n1[x + 1]) + w.diag, d = n1[x] + w.hv;
    out[x] = std::min(out[x], std::min(std::min(a, b), std::min(c, d)));
  }
}
}  // namespace

/// The forward pass over one row's span r[0, n) with AVX2 (its integer minimum is one instruction; SSE2 has none;
/// call only when depth_detail::avx2Available()), 8 columns a step: r[x] = mask[x] ? far : 0, its
/// rowNeighbours over the rows r - step and r - 2 step, then left to right r[x] = min(r[x], r[x - 1] + hv)
/// from r[-1]. That running minimum is, exactly in these integers (no sum reaches 2^31), min(r[-1] + (x + 1) hv,
/// min over j <= x of r[j] + (x - j) hv): within a block of 8 a prefix minimum of r[j] - j hv, then the block's
/// carry. The same integers as the scalar passes. False, nothing done, in a build without AVX2.
bool forwardRowAvx2(const unsigned char* mask, int* r, int step, int n, int far, const Weights& w);

/// The backward pass over r[0, n) with AVX2: rowNeighbours over r + step and r + 2 step, then right to left
/// r[x] = min(r[x], r[x + 1] + hv) from r[n]; *row_max the largest r[x] of the span. False in a build without AVX2.
bool backwardRowAvx2(int* r, int step, int n, const Weights& w, int* row_max);
}  // namespace chamfer_detail
}  // namespace torso_tracker
