// gaussianThreshold (fixed_gaussian.hpp) against cv::GaussianBlur + cv::threshold: the same bytes everywhere.
#include <torso_tracker/fixed_gaussian.hpp>
#include <torso_tracker/preprocessing.hpp>

#include "shapes.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

using namespace torso_tracker;

namespace
{
cv::Mat reference(const cv::Mat& src, int w, double sigma, int t)
{
  cv::Mat blurred;
  cv::GaussianBlur(src, blurred, cv::Size(w, w), sigma, sigma, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
  cv::threshold(blurred, blurred, t, 255, cv::THRESH_BINARY);
  return blurred;
}

int differing(const cv::Mat& src, int w, double sigma, int t)
{
  cv::Mat out(src.size(), CV_8UC1, cv::Scalar(77)), mask;
  gaussianThreshold(src, out, w, sigma, t, mask);
  cv::Mat diff;
  cv::compare(out, reference(src, w, sigma, t), diff, cv::CMP_NE);
  return cv::countNonZero(diff);
}

cv::Mat blobs(cv::RNG& rng, cv::Size size, bool grey)
{
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  for (int i = 0, n = rng.uniform(1, 12); i < n; ++i)
    cv::ellipse(m, cv::Point(rng.uniform(-5, size.width + 5), rng.uniform(-5, size.height + 5)),
                cv::Size(rng.uniform(1, 30), rng.uniform(1, 30)), rng.uniform(0, 180), 0, 360,
                cv::Scalar(grey ? rng.uniform(1, 256) : 255), cv::FILLED);
  for (int i = 0, n = rng.uniform(0, 40); i < n; ++i)  // salt
    m.at<uchar>(rng.uniform(0, size.height), rng.uniform(0, size.width)) = grey ? rng.uniform(0, 256) : 255;
  return m;
}
}  // namespace

TEST(FixedGaussian, ReplicatesOpenCVForThePipelinesKernel)
{
  EXPECT_TRUE(gaussianThresholdIsExact(7, 1.5));  // sigma 1.5: the default (w = 1 + 2 * int(2.5 sigma))
}

TEST(FixedGaussian, SameBytesAsGaussianBlurAndThreshold)
{
  cv::RNG rng(1616);
  for (int i = 0; i < 300; ++i)
  {
    const cv::Size size(rng.uniform(1, 90), rng.uniform(1, 70));
    const double sigma = std::vector<double>{1.0, 1.5, 2.0, 3.1}[static_cast<size_t>(i % 4)];
    const int w = 1 + 2 * static_cast<int>(2.5 * sigma);
    const int t = rng.uniform(1, 255);
    const cv::Mat src = blobs(rng, size, i % 3 == 0);
    ASSERT_EQ(differing(src, w, sigma, t), 0) << "image " << i << " " << size << " sigma " << sigma << " t " << t;
  }
}

TEST(FixedGaussian, SameBytesOnTheStickFigureAndOnViews)
{
  for (int t : {1, 80, 127, 200, 254})
  {
    const cv::Mat figure = test::stickFigure();
    EXPECT_EQ(differing(figure, 7, 1.5, t), 0) << t;
    const cv::Mat view = figure(cv::Rect(100, 40, 123, 151));  // a submatrix, as the pipeline's ROI
    EXPECT_EQ(differing(view, 7, 1.5, t), 0) << t;
    EXPECT_EQ(differing(cv::Mat(37, 41, CV_8UC1, cv::Scalar(255)), 7, 1.5, t), 0) << t;  // all figure
    EXPECT_EQ(differing(cv::Mat::zeros(5, 3, CV_8UC1), 7, 1.5, t), 0) << t;
  }
}

namespace
{
int differingZeroOr255(const cv::Mat& src, int w, double sigma, int t)
{
  cv::Mat out(src.size(), CV_8UC1, cv::Scalar(77));
  if (!gaussianThresholdZeroOr255(src, out, w, sigma, t))
    return -1;
  cv::Mat diff;
  cv::compare(out, reference(src, w, sigma, t), diff, cv::CMP_NE);
  return cv::countNonZero(diff);
}
}  // namespace

TEST(FixedGaussian, ZeroOr255SameBytesAsGaussianBlurAndThreshold)
{
  cv::RNG rng(1618);
  for (int i = 0; i < 600; ++i)
  {
    const cv::Size size(rng.uniform(1, 120), rng.uniform(1, 70));
    const double sigma = std::vector<double>{1.0, 1.5, 2.0, 3.1}[static_cast<size_t>(i % 4)];
    const int w = 1 + 2 * static_cast<int>(2.5 * sigma);
    const int t = i < 255 ? i : rng.uniform(0, 255);
    const cv::Mat src = blobs(rng, size, false);
    ASSERT_EQ(differingZeroOr255(src, w, sigma, t), 0) << "image " << i << " " << size << " sigma " << sigma << " t " << t;
    const cv::Rect view(size.width / 3, size.height / 4, size.width - size.width / 3, size.height - size.height / 4);
    ASSERT_EQ(differingZeroOr255(src(view), w, sigma, t), 0) << "view of image " << i;
  }
  for (int t : {0, 1, 80, 127, 200, 254})
  {
    const cv::Mat figure = test::stickFigure();
    EXPECT_EQ(differingZeroOr255(figure, 7, 1.5, t), 0) << t;
    EXPECT_EQ(differingZeroOr255(figure(cv::Rect(100, 40, 123, 151)), 7, 1.5, t), 0) << t;
    EXPECT_EQ(differingZeroOr255(cv::Mat(37, 41, CV_8UC1, cv::Scalar(255)), 7, 1.5, t), 0) << t;  // all figure
    EXPECT_EQ(differingZeroOr255(cv::Mat::zeros(5, 3, CV_8UC1), 7, 1.5, t), 0) << t;
  }
}

TEST(FixedGaussian, ZeroOr255RefusesWhatItCannotReplicate)
{
  const cv::Mat figure = test::stickFigure();
  cv::Mat out(figure.size(), CV_8UC1, cv::Scalar(77));
  EXPECT_FALSE(gaussianThresholdZeroOr255(figure, out, 7, 1.5, 255));
  EXPECT_FALSE(gaussianThresholdZeroOr255(figure, out, 7, 1.5, -1));
  EXPECT_FALSE(gaussianThresholdZeroOr255(figure, out, 6, 1.5, 80));  // even width: not OpenCV's kernel
  EXPECT_EQ(cv::countNonZero(out != 77), 0);  // untouched
}

TEST(NonZeroBounds, SameAsBoundingRect)
{
  cv::RNG rng(1617);
  for (int i = 0; i < 400; ++i)
  {
    const cv::Size size(rng.uniform(1, 100), rng.uniform(1, 60));
    cv::Mat m = i % 5 == 0 ? cv::Mat::zeros(size, CV_8UC1) : blobs(rng, size, i % 2 == 0);
    if (i % 7 == 0)
      m = m(cv::Rect(0, 0, std::max(1, size.width / 2), size.height));  // a view (row step > width)
    ASSERT_EQ(nonZeroBounds(m), cv::boundingRect(m)) << i << " " << size;
  }
  const cv::Mat figure = test::stickFigure();
  EXPECT_EQ(nonZeroBounds(figure), cv::boundingRect(figure));
  cv::Mat one = cv::Mat::zeros(240, 320, CV_8UC1);
  one.at<uchar>(239, 319) = 3;
  EXPECT_EQ(nonZeroBounds(one), cv::Rect(319, 239, 1, 1));
}
