#include <torso_tracker/pixel_box.hpp>

#include <algorithm>
#include <cmath>

namespace torso_tracker
{
namespace
{
// [first, last] pixel indices whose centres lie in [lo, hi] (a box between two centres: the pixel its centre is in),
// clipped to [0, n - 1]; false when nothing is left.
bool pixelSpan(double lo, double hi, int n, double& first, double& last)
{
  first = std::ceil(lo);
  last = std::floor(hi);
  if (first > last)
    first = last = std::floor(0.5 * (lo + hi) + 0.5);
  first = std::max(first, 0.0);
  last = std::min(last, static_cast<double>(n) - 1.0);
  return first <= last;
}
}  // namespace

cv::Rect pixelBox(const cv::Rect2f& box, const cv::Size& size)
{
  if (!std::isfinite(box.x) || !std::isfinite(box.y) || !std::isfinite(box.width) || !std::isfinite(box.height) ||
      !(box.width > 0.f) || !(box.height > 0.f) || size.width <= 0 || size.height <= 0)
    return cv::Rect();
  const double x = box.x, y = box.y;
  double x0, x1, y0, y1;
  if (!pixelSpan(x, x + box.width, size.width, x0, x1) || !pixelSpan(y, y + box.height, size.height, y0, y1))
    return cv::Rect();
  return cv::Rect(static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0) + 1, static_cast<int>(y1 - y0) + 1);
}

}  // namespace torso_tracker
