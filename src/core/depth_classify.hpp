// The depth front end's per-row AVX2 kernels (private to src/core: depth_silhouette.cpp, binary_morphology.cpp).
#pragma once

#include <cstdint>

namespace torso_tracker
{
namespace depth_detail
{
/// The constants of one classification pass (DepthSilhouetteParams as floats).
struct ClassifyConstants
{
  float lo, hi, a, b, rate;
  bool initialised;
  uint8_t unknown_fg;
};

/// True when this CPU runs the AVX2 kernels (checked once).
bool avx2Available();

/// Pixels [0, n - n % 32) of a row by the rules of DepthSilhouette's classification, 8 at a time with
/// AVX2 (the same float operations as the scalar rules, no FMA: the same results); returns how many were
/// done; `hole` (255 where there is no return) may be null. Call only when avx2Available().
int classifyRowAvx2(const uint16_t* in, float* bg, uint8_t* out, uint8_t* hole, int n, float scale,
                    const ClassifyConstants& k);
int classifyRowAvx2(const float* in, float* bg, uint8_t* out, uint8_t* hole, int n, float scale,
                    const ClassifyConstants& k);

/// Row packing of binary_morphology's BitImage, 32 pixels at a time (call only when avx2Available()); each
/// returns how many pixels it did (a multiple of 32). packRowAvx2 ORs bit c % 64 of bits[c / 64] where
/// mask[c] is non-zero (bits zeroed by the caller); unpackRowAvx2 writes mask[c] = 255 or 0.
int packRowAvx2(const uint8_t* mask, uint64_t* bits, int n);
int unpackRowAvx2(const uint64_t* bits, uint8_t* mask, int n);
}  // namespace depth_detail
}  // namespace torso_tracker
