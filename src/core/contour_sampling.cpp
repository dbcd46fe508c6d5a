#include <torso_tracker/contour_sampling.hpp>

#include <algorithm>
#include <cmath>

#ifdef __SSE2__
#include <xmmintrin.h>
#endif

namespace torso_tracker
{
namespace
{
// Circular 1-D Gaussian over the chain: removes the pixel staircase and most cocircular quadruples,
// which would otherwise make many right-angled (degenerate) triangles.
std::vector<cv::Point2f> smoothLoop(const std::vector<cv::Point2f>& pts, double sigma)
{
  const int n = static_cast<int>(pts.size());
  if (sigma <= 0.0 || n < 5)
    return pts;
  const int half = std::min(static_cast<int>(std::ceil(3.0 * sigma)), (n - 1) / 2);
  std::vector<float> w(2 * half + 1);
  float sum = 0.f;
  for (int k = -half; k <= half; ++k)
    sum += w[k + half] = static_cast<float>(std::exp(-0.5 * k * k / (sigma * sigma)));
  for (float& v : w)
    v /= sum;
  std::vector<cv::Point2f> out(n);
  const int taps = 2 * half + 1;
  for (int i = 0; i < n; ++i)
  {
    // The window pts[i - half .. i + half] around the loop: the same products, summed in the same order, with the
    // index wrapped only where the window crosses the loop's start.
#ifdef __SSE2__
    // Two outputs at once where neither window wraps: lanes (x, y) of i and of i + 1, each lane's products and sums
    // the float operations of the scalar loop.
    if (i >= half && i + 1 + half < n)
    {
      const float* q = reinterpret_cast<const float*>(pts.data() + (i - half));
      __m128 acc2 = _mm_setzero_ps();
      for (int k = 0; k < taps; ++k)
        acc2 = _mm_add_ps(acc2, _mm_mul_ps(_mm_loadu_ps(q + 2 * k), _mm_set1_ps(w[k])));
      _mm_storeu_ps(reinterpret_cast<float*>(out.data() + i), acc2);
      ++i;
      continue;
    }
#endif
    cv::Point2f acc(0.f, 0.f);
    if (i >= half && i + half < n)
    {
      const cv::Point2f* q = pts.data() + (i - half);
      for (int k = 0; k < taps; ++k)
        acc += w[k] * q[k];
    }
    else
    {
      int j = i - half < 0 ? i - half + n : i - half;
      for (int k = 0; k < taps; ++k)
      {
        acc += w[k] * pts[j];
        j = j + 1 == n ? 0 : j + 1;
      }
    }
    out[i] = acc;
  }
  return out;
}
}  // namespace

std::vector<cv::Point2f> resampleLoop(const std::vector<cv::Point2f>& loop, double spacing, int max_samples)
{
  const int n = static_cast<int>(loop.size());
  if (n < 3)
    return loop;
  std::vector<double> cum(n + 1, 0.0);
  for (int i = 0; i < n; ++i)
  {
    const cv::Point2f d = loop[i + 1 < n ? i + 1 : 0] - loop[i];
    cum[i + 1] = cum[i] + std::sqrt(static_cast<double>(d.dot(d)));
  }
  const double length = cum[n];
  if (!(length > 0.0) || !std::isfinite(length))
    return {};
  int count = static_cast<int>(std::lround(length / std::max(spacing, 1e-3)));
  count = std::min(std::max(count, 3), std::max(max_samples, 3));
  const double step = length / count;
  std::vector<cv::Point2f> out;
  out.reserve(count);
  int seg = 0;
  for (int k = 0; k < count; ++k)
  {
    const double s = k * step;
    while (seg < n - 1 && cum[seg + 1] < s)
      ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const float t = len > 0.0 ? static_cast<float>((s - cum[seg]) / len) : 0.f;
    const cv::Point2f p = loop[seg] + t * (loop[(seg + 1) % n] - loop[seg]);
    if (out.empty() || cv::norm(p - out.back()) > 1e-4)
      out.push_back(p);
  }
  if (out.size() > 1 && cv::norm(out.front() - out.back()) <= 1e-4)
    out.pop_back();
  return out;
}

double figureSpacing(const SamplingParams& params, double figure_height)
{
  if (!(params.reference_height > 0.0) || !(figure_height > params.reference_height))
    return params.spacing;
  return params.spacing * (figure_height / params.reference_height);
}

std::vector<cv::Point2f> sampleContour(const std::vector<cv::Point>& contour, const SamplingParams& params)
{
  std::vector<cv::Point2f> pts;
  pts.reserve(contour.size());
  for (const cv::Point& p : contour)
    pts.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  if (pts.size() < 3)
    return pts;
  const auto [lo, hi] = std::minmax_element(contour.begin(), contour.end(),
                                            [](const cv::Point& a, const cv::Point& b) { return a.y < b.y; });
  const double height = static_cast<double>(hi->y - lo->y + 1);
  return resampleLoop(smoothLoop(pts, params.smoothing_sigma), figureSpacing(params, height), params.max_samples);
}

}  // namespace torso_tracker
