// pixelBox: the core's pixel-centre coordinates -> the pixels a box holds (issue 15, the camera box left of the labels).
#include <torso_tracker/pixel_box.hpp>

#include <gtest/gtest.h>

#include <limits>

using torso_tracker::pixelBox;

TEST(PixelBox, ABoxOnAContourThroughColumnsXaToXbHoldsExactlyThoseColumns)
{
  // A silhouette of columns 10..29 and rows 20..29 has its contour at x = 10 and 29, y = 20 and 29.
  EXPECT_EQ(pixelBox(cv::Rect2f(10.f, 20.f, 19.f, 9.f), cv::Size(100, 100)), cv::Rect(10, 20, 20, 10));
}

TEST(PixelBox, HoldsThePixelsWhoseCentresLieInTheBoxClippedToTheImage)
{
  EXPECT_EQ(pixelBox(cv::Rect2f(10.4f, 20.6f, 5.2f, 7.0f), cv::Size(100, 100)), cv::Rect(11, 21, 5, 7));
  EXPECT_EQ(pixelBox(cv::Rect2f(-5.f, 90.f, 20.f, 20.f), cv::Size(100, 95)), cv::Rect(0, 90, 16, 5));
  EXPECT_EQ(pixelBox(cv::Rect2f(10.1f, 20.6f, 0.3f, 0.3f), cv::Size(100, 100)), cv::Rect(10, 21, 1, 1));
}

TEST(PixelBox, EmptyNonFiniteOrOutsideBoxesHoldNoPixel)
{
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (const cv::Rect2f& box : {cv::Rect2f(), cv::Rect2f(5, 5, 0, 10), cv::Rect2f(5, 5, 10, -1), cv::Rect2f(200, 200, 10, 10),
                                cv::Rect2f(-50, -50, 10, 10), cv::Rect2f(nan, 0, 10, 10), cv::Rect2f(0, 0, inf, 10),
                                cv::Rect2f(-3e38f, 0, 1e38f, 10)})
    EXPECT_TRUE(pixelBox(box, cv::Size(100, 100)).empty()) << box;
  EXPECT_EQ(pixelBox(cv::Rect2f(-3e38f, 0, 3e38f, 10), cv::Size(100, 100)), cv::Rect(0, 0, 1, 11));  // [-3e38, 0]: column 0
  EXPECT_TRUE(pixelBox(cv::Rect2f(5, 5, 10, 10), cv::Size(0, 100)).empty());
}
