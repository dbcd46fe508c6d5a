// The inscribed ball's row step compiled with -mavx2 (CMakeLists.txt); chosen at run time.
#include "chamfer_row.hpp"

namespace torso_tracker
{
namespace chamfer_detail
{
bool rowNeighboursAvx2(const int* n1, const int* n2, int* out, int width, const Weights& w)
{
#if defined(__AVX2__)
  rowNeighbours(n1, n2, out, width, w);
  return true;
#else
  (void)n1, (void)n2, (void)out, (void)width, (void)w;
  return false;
#endif
}
}  // namespace chamfer_detail
}  // namespace torso_tracker
