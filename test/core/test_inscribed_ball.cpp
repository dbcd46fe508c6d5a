// inscribedBall against the OpenCV calls it replaces (issue 16): the same maximum, bit for bit, at the same pixel.
#include <torso_tracker/inscribed_ball.hpp>

#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace torso_tracker
{
namespace
{
void expectSameAsOpenCv(const cv::Mat& mask)
{
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_5);
  double radius = 0.0;
  cv::Point at;
  cv::minMaxLoc(dist, nullptr, &radius, nullptr, &at);
  const InscribedBall ball = inscribedBall(mask);
  const float expected = static_cast<float>(radius);
  EXPECT_EQ(0, std::memcmp(&expected, &ball.radius, sizeof expected)) << expected << " vs " << ball.radius;
  EXPECT_EQ(at, ball.at);
}

// Blobs of ellipses and rectangles, sometimes touching the image's edge, sometimes with salt.
cv::Mat randomMask(std::mt19937& rng)
{
  std::uniform_int_distribution<int> side(1, 90), count(1, 5);
  cv::Mat m = cv::Mat::zeros(side(rng), side(rng), CV_8UC1);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int k = count(rng); k > 0; --k)
  {
    const cv::Point c(static_cast<int>(u(rng) * m.cols), static_cast<int>(u(rng) * m.rows));
    const cv::Size axes(1 + static_cast<int>(u(rng) * m.cols / 2), 1 + static_cast<int>(u(rng) * m.rows / 2));
    if (u(rng) < 0.5f)
      cv::ellipse(m, c, axes, 360.f * u(rng), 0, 360, cv::Scalar(255), cv::FILLED);
    else
      cv::rectangle(m, cv::Rect(c - cv::Point(axes), axes * 2), cv::Scalar(200), cv::FILLED);
  }
  if (u(rng) < 0.3f)
    for (int i = 0; i < m.rows * m.cols / 20; ++i)
      m.at<uint8_t>(static_cast<int>(u(rng) * m.rows) % m.rows, static_cast<int>(u(rng) * m.cols) % m.cols) ^= 255;
  return m;
}

TEST(InscribedBall, SameAsDistanceTransformAndMinMaxLoc)
{
  std::mt19937 rng(16);
  for (int i = 0; i < 600; ++i)
    expectSameAsOpenCv(randomMask(rng));
}

// Spans of hundreds of columns: the AVX2 passes run many blocks of 8 and carry between them.
TEST(InscribedBall, WideMasksSameAsDistanceTransform)
{
  std::mt19937 rng(18);
  std::uniform_int_distribution<int> side(1, 420), count(1, 6);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int i = 0; i < 120; ++i)
  {
    cv::Mat m = cv::Mat::zeros(side(rng) / (i % 3 == 0 ? 8 : 1) + 1, side(rng), CV_8UC1);
    for (int k = count(rng); k > 0; --k)
    {
      const cv::Point c(static_cast<int>(u(rng) * m.cols), static_cast<int>(u(rng) * m.rows));
      const cv::Size axes(1 + static_cast<int>(u(rng) * m.cols / 2), 1 + static_cast<int>(u(rng) * m.rows / 2));
      cv::ellipse(m, c, axes, 360.f * u(rng), 0, 360, cv::Scalar(255), cv::FILLED);
    }
    if (i % 4 == 1)
      for (int j = 0; j < m.rows * m.cols / 30; ++j)
        m.at<uint8_t>(static_cast<int>(u(rng) * m.rows) % m.rows, static_cast<int>(u(rng) * m.cols) % m.cols) ^= 255;
    expectSameAsOpenCv(m);
  }
}

TEST(InscribedBall, ViewsAndMasksWithoutAZeroPixel)
{
  std::mt19937 rng(17);
  for (int i = 0; i < 200; ++i)
  {
    const cv::Mat m = randomMask(rng);
    if (m.rows > 4 && m.cols > 4)
      expectSameAsOpenCv(m(cv::Rect(1, 2, m.cols - 3, m.rows - 4)));  // a view: its own step
  }
  expectSameAsOpenCv(cv::Mat(7, 9, CV_8UC1, cv::Scalar(255)));  // no zero pixel: OpenCV's own answer
  expectSameAsOpenCv(cv::Mat(1, 1, CV_8UC1, cv::Scalar(1)));
  expectSameAsOpenCv(cv::Mat::zeros(5, 4, CV_8UC1));  // all zero: the maximum 0 at the first pixel
}

TEST(InscribedBall, LargeMaskThenASmallOne)
{
  cv::Mat m = cv::Mat::zeros(1200, 1100, CV_8UC1);  // 5 MB of distances: over kKeepBytes, let go after the call
  cv::circle(m, cv::Point(500, 600), 480, cv::Scalar(255), cv::FILLED);
  expectSameAsOpenCv(m);
  expectSameAsOpenCv(m(cv::Rect(0, 0, 40, 30)));
}
}  // namespace
}  // namespace torso_tracker
