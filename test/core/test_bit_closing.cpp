// closeZeroOr255 against the cv::morphologyEx closing it replaces in pre-processing (issue 16): the same pixels.
#include <torso_tracker/binary_morphology.hpp>

#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <random>

namespace torso_tracker
{
namespace
{
// 0/255 blobs with salt and holes, sometimes touching the image's edge.
cv::Mat randomSilhouette(std::mt19937& rng)
{
  std::uniform_int_distribution<int> side(1, 200);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  cv::Mat m = cv::Mat::zeros(side(rng), side(rng), CV_8UC1);
  for (int k = 1 + static_cast<int>(u(rng) * 4); k > 0; --k)
    cv::ellipse(m, cv::Point(static_cast<int>(u(rng) * m.cols), static_cast<int>(u(rng) * m.rows)),
                cv::Size(1 + static_cast<int>(u(rng) * m.cols / 2), 1 + static_cast<int>(u(rng) * m.rows / 2)),
                360.f * u(rng), 0, 360, cv::Scalar(255), cv::FILLED);
  for (int i = 0; i < m.rows * m.cols / 15; ++i)
    m.at<uint8_t>(static_cast<int>(u(rng) * m.rows) % m.rows, static_cast<int>(u(rng) * m.cols) % m.cols) ^= 255;
  return m;
}

void expectSameClosing(const cv::Mat& src, int size, BitClosing& work)
{
  const cv::Mat element = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(size, size));
  KernelRuns runs;
  ASSERT_TRUE(kernelRuns(element, &runs));
  cv::Mat expected, got(src.size(), CV_8UC1, cv::Scalar(7));
  cv::morphologyEx(src, expected, cv::MORPH_CLOSE, element, cv::Point(-1, -1), 1,
                   cv::BORDER_CONSTANT | cv::BORDER_ISOLATED, 0);
  ASSERT_TRUE(closeZeroOr255(src, got, runs, work));
  EXPECT_EQ(0, cv::norm(expected, got, cv::NORM_INF)) << src.size() << " kernel " << size;
}

TEST(BitClosing, SameAsMorphologyExOnZeroOr255Images)
{
  std::mt19937 rng(16);
  BitClosing work;  // one kept set of buffers across sizes, as pre-processing keeps it
  for (int i = 0; i < 400; ++i)
    expectSameClosing(randomSilhouette(rng), 2 + i % 6, work);
}

TEST(BitClosing, ViewsAndImagesWithOtherValues)
{
  std::mt19937 rng(17);
  BitClosing work;
  for (int i = 0; i < 100; ++i)
  {
    const cv::Mat big = randomSilhouette(rng);
    const cv::Rect inner(big.cols / 4, big.rows / 4, big.cols - big.cols / 2, big.rows - big.rows / 2);
    if (inner.area() > 0)
      expectSameClosing(big(inner), 3, work);  // BORDER_ISOLATED: the view's surroundings are not read
  }
  cv::Mat grey = randomSilhouette(rng), out(grey.size(), CV_8UC1, cv::Scalar(7));
  grey.at<uint8_t>(0, 0) = 128;
  KernelRuns runs;
  ASSERT_TRUE(kernelRuns(cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)), &runs));
  EXPECT_FALSE(closeZeroOr255(grey, out, runs, work));
  EXPECT_EQ(cv::countNonZero(out != 7), 0);  // untouched
}

// morphBits' two paths: a rectangle (one horizontal image, consecutive rows) and any other kernel of runs.
TEST(BitMorphology, DilateAndErodeSameAsOpenCvForRectanglesAndOtherShapes)
{
  std::mt19937 rng(18);
  std::uniform_int_distribution<int> side(1, 9);
  MorphScratch scratch;
  for (int i = 0; i < 300; ++i)
  {
    const cv::Mat src = randomSilhouette(rng);
    const int shape = i % 3 == 0 ? cv::MORPH_RECT : i % 3 == 1 ? cv::MORPH_ELLIPSE : cv::MORPH_CROSS;
    const cv::Mat element = cv::getStructuringElement(shape, cv::Size(side(rng), side(rng)));
    KernelRuns runs;
    if (!kernelRuns(element, &runs))
      continue;
    BitImage bits, out;
    bits.create(src.size());
    bits.fromMask(src);
    for (const bool dilate : {true, false})
    {
      cv::Mat expected, got(src.size(), CV_8UC1);
      if (dilate)
        cv::dilate(src, expected, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
      else
        cv::erode(src, expected, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
      morphBits(bits, out, runs, dilate, scratch);
      out.toMask(got);
      ASSERT_EQ(0, cv::norm(expected, got, cv::NORM_INF)) << i << " " << src.size() << " " << element.size()
                                                          << " shape " << shape << " dilate " << dilate;
    }
  }
}
}  // namespace
}  // namespace torso_tracker
