// sampleContour's circular Gaussian (issue 16: its window read without a modulo, two outputs a step with SSE2)
// against the smoothing written plainly: the same floats, so the same resampled loop.
#include <torso_tracker/contour_sampling.hpp>

#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace torso_tracker
{
namespace
{
std::vector<cv::Point2f> plainSmoothing(const std::vector<cv::Point2f>& pts, double sigma)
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
  for (int i = 0; i < n; ++i)
  {
    cv::Point2f acc(0.f, 0.f);
    for (int k = -half; k <= half; ++k)
      acc += w[k + half] * pts[(i + k + n) % n];
    out[i] = acc;
  }
  return out;
}
}  // namespace

TEST(ContourSmoothing, SameFloatsAsThePlainCircularGaussian)
{
  std::mt19937 rng(19);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  int loops = 0;
  for (int i = 0; i < 400; ++i)
  {
    cv::Mat m = cv::Mat::zeros(5 + static_cast<int>(u(rng) * 200), 5 + static_cast<int>(u(rng) * 200), CV_8UC1);
    cv::ellipse(m, cv::Point(m.cols / 2, m.rows / 2), cv::Size(1 + static_cast<int>(u(rng) * m.cols / 2),
                                                               1 + static_cast<int>(u(rng) * m.rows / 2)),
                u(rng) * 180.f, 0, 360, cv::Scalar(255), cv::FILLED);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    SamplingParams p;
    p.smoothing_sigma = i % 7 == 0 ? 0.0 : 0.2 + u(rng) * 6.0;
    p.spacing = 1.0 + u(rng) * 6.0;
    for (const auto& c : contours)
    {
      if (c.size() < 3)
        continue;
      std::vector<cv::Point2f> pts(c.begin(), c.end());
      const auto [lo, hi] = std::minmax_element(c.begin(), c.end(), [](const cv::Point& a, const cv::Point& b) {
        return a.y < b.y;
      });
      const double height = static_cast<double>(hi->y - lo->y + 1);
      const auto expected = resampleLoop(plainSmoothing(pts, p.smoothing_sigma), figureSpacing(p, height), p.max_samples);
      const auto got = sampleContour(c, p);
      ASSERT_EQ(expected.size(), got.size()) << i;
      for (size_t k = 0; k < got.size(); ++k)
      {
        ASSERT_EQ(expected[k].x, got[k].x) << i << " " << k;  // exactly: the same float operations
        ASSERT_EQ(expected[k].y, got[k].y) << i << " " << k;
      }
      ++loops;
    }
  }
  EXPECT_GT(loops, 300);
}
}  // namespace torso_tracker
