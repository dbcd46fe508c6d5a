// outerContour against cv::findContours (issue 16): the same points in the same order from the same start.
#include <torso_tracker/outer_contour.hpp>

#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <random>

namespace torso_tracker
{
namespace
{
// Ellipses, rectangles, lines and salt: thin parts, holes, single pixels and diagonal joints.
cv::Mat randomShapes(std::mt19937& rng)
{
  std::uniform_int_distribution<int> side(1, 70), count(1, 6);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  cv::Mat m = cv::Mat::zeros(side(rng), side(rng), CV_8UC1);
  for (int k = count(rng); k > 0; --k)
  {
    const cv::Point c(static_cast<int>(u(rng) * m.cols), static_cast<int>(u(rng) * m.rows));
    const cv::Size axes(static_cast<int>(u(rng) * m.cols / 2), static_cast<int>(u(rng) * m.rows / 2));
    const float kind = u(rng);
    if (kind < 0.4f)
      cv::ellipse(m, c, axes, 360.f * u(rng), 0, 360, cv::Scalar(255), cv::FILLED);
    else if (kind < 0.7f)
      cv::rectangle(m, cv::Rect(c - cv::Point(axes), axes * 2), cv::Scalar(7), cv::FILLED);
    else
      cv::line(m, c, c + cv::Point(axes), cv::Scalar(255), 1 + static_cast<int>(u(rng) * 2.f));
  }
  if (u(rng) < 0.4f)
    for (int i = 0; i < m.rows * m.cols / 10; ++i)
      m.at<uint8_t>(static_cast<int>(u(rng) * m.rows) % m.rows, static_cast<int>(u(rng) * m.cols) % m.cols) ^= 255;
  return m;
}

// The 8-connected component of m's first non-zero pixel, with a zero border of `margin` around m.
cv::Mat firstComponent(const cv::Mat& m, int margin)
{
  cv::Mat labels;
  cv::connectedComponents(m != 0, labels, 8, CV_32S);
  cv::Mat one = cv::Mat::zeros(m.rows + 2 * margin, m.cols + 2 * margin, CV_8UC1);
  cv::Mat inner = one(cv::Rect(margin, margin, m.cols, m.rows));
  inner.setTo(cv::Scalar(255), labels == 1);
  return one;
}

void expectSameAsFindContours(const cv::Mat& mask)
{
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Point> out;
  ASSERT_TRUE(outerContour(mask, out));
  ASSERT_EQ(1u, contours.size());
  EXPECT_EQ(contours[0], out);
}

TEST(OuterContour, SameAsFindContoursOnOneComponent)
{
  std::mt19937 rng(16);
  int traced = 0;
  for (int i = 0; i < 3000; ++i)
  {
    const cv::Mat m = randomShapes(rng);
    if (cv::countNonZero(m) == 0)
      continue;
    expectSameAsFindContours(firstComponent(m, 1 + i % 3));
    ++traced;
  }
  EXPECT_GT(traced, 2500);
}

TEST(OuterContour, ViewsSinglePixelsAndLines)
{
  std::mt19937 rng(17);
  for (int i = 0; i < 500; ++i)
  {
    const cv::Mat m = randomShapes(rng);
    if (cv::countNonZero(m) == 0)
      continue;
    const cv::Mat big = firstComponent(m, 4);
    expectSameAsFindContours(big(cv::Rect(3, 3, big.cols - 6, big.rows - 6)));  // step != cols
  }
  cv::Mat dot = cv::Mat::zeros(3, 3, CV_8UC1);
  dot.at<uint8_t>(1, 1) = 1;
  expectSameAsFindContours(dot);
  cv::Mat diagonal = cv::Mat::zeros(9, 9, CV_8UC1);
  for (int k = 1; k < 8; ++k)
    diagonal.at<uint8_t>(k, 8 - k) = 255;
  expectSameAsFindContours(diagonal);
}

TEST(OuterContour, FalseWhenEmptyOrTouchingTheBorder)
{
  std::vector<cv::Point> out{{1, 1}};
  EXPECT_FALSE(outerContour(cv::Mat::zeros(5, 5, CV_8UC1), out));
  EXPECT_TRUE(out.empty());
  cv::Mat m = cv::Mat::zeros(5, 5, CV_8UC1);
  m.at<uint8_t>(2, 4) = 255;
  EXPECT_FALSE(outerContour(m, out));
  m.at<uint8_t>(2, 4) = 0;
  m.at<uint8_t>(4, 2) = 255;
  EXPECT_FALSE(outerContour(m, out));
  EXPECT_FALSE(outerContour(cv::Mat::ones(2, 2, CV_8UC1), out));
}

void expectSameExternalContours(const cv::Mat& m, const cv::Point& offset)
{
  std::vector<std::vector<cv::Point>> expected, out{{cv::Point(1, 2)}};
  cv::findContours(m, expected, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, offset);
  externalContours(m, out, offset);
  ASSERT_EQ(expected, out) << m.size() << " offset " << offset;
}

// Rings inside rings (a figure in a hole: not external; one whose wall is a pixel thick: OpenCV's marks decide),
// and every shape randomShapes draws, touching the image's edge too.
cv::Mat nestedRings(std::mt19937& rng)
{
  std::uniform_int_distribution<int> side(8, 120);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  cv::Mat m = cv::Mat::zeros(side(rng), side(rng), CV_8UC1);
  const cv::Point c(static_cast<int>(u(rng) * m.cols), static_cast<int>(u(rng) * m.rows));
  for (int r = std::max(m.cols, m.rows) / 2; r > 0; r -= 1 + static_cast<int>(u(rng) * 6.f))
    cv::circle(m, c + cv::Point(static_cast<int>(u(rng) * 3.f), 0), r, cv::Scalar(u(rng) < 0.5f ? 0 : 255),
               u(rng) < 0.3f ? cv::FILLED : 1 + static_cast<int>(u(rng) * 2.f));
  return m;
}
}  // namespace

TEST(ExternalContours, SameAsFindContoursExternalNone)
{
  std::mt19937 rng(161);
  std::uniform_int_distribution<int> shift(-40, 40);
  for (int i = 0; i < 4000; ++i)
  {
    const cv::Mat m = i % 3 == 2 ? nestedRings(rng) : randomShapes(rng);
    expectSameExternalContours(m, i % 2 ? cv::Point(shift(rng), shift(rng)) : cv::Point());
    if (m.rows > 4 && m.cols > 4)
      expectSameExternalContours(m(cv::Rect(1, 2, m.cols - 3, m.rows - 4)), cv::Point(3, -1));  // a view
  }
}

TEST(ExternalContours, EdgeCases)
{
  expectSameExternalContours(cv::Mat::zeros(1, 1, CV_8UC1), cv::Point());
  expectSameExternalContours(cv::Mat::ones(1, 1, CV_8UC1), cv::Point());
  expectSameExternalContours(cv::Mat(1, 40, CV_8UC1, cv::Scalar(3)), cv::Point(5, 5));
  expectSameExternalContours(cv::Mat(37, 1, CV_8UC1, cv::Scalar(255)), cv::Point());
  expectSameExternalContours(cv::Mat(20, 33, CV_8UC1, cv::Scalar(255)), cv::Point());
  cv::Mat checker(17, 35, CV_8UC1);
  for (int y = 0; y < checker.rows; ++y)
    for (int x = 0; x < checker.cols; ++x)
      checker.at<uint8_t>(y, x) = (x + y) % 2 ? 255 : 0;
  expectSameExternalContours(checker, cv::Point());
  std::vector<std::vector<cv::Point>> out{{cv::Point()}};
  externalContours(cv::Mat(), out);
  EXPECT_TRUE(out.empty());
}
}  // namespace torso_tracker
