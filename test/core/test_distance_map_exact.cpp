// DistanceMap computes its distances when read; they must be cv::distanceTransform's (DIST_L2, PRECISE) exactly.
#include <torso_tracker/matching.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace torso_tracker;

namespace
{
std::vector<std::vector<cv::Point2f>> randomContours(cv::RNG& rng, const cv::Rect& roi)
{
  std::vector<std::vector<cv::Point2f>> contours(static_cast<size_t>(rng.uniform(1, 4)));
  for (auto& c : contours)
  {
    const cv::Point2f centre(static_cast<float>(rng.uniform(roi.x - 20, roi.br().x + 20)),
                             static_cast<float>(rng.uniform(roi.y - 20, roi.br().y + 20)));
    const int n = rng.uniform(1, 60);
    const double a = rng.uniform(1.0, 80.0), b = rng.uniform(1.0, 80.0);
    for (int i = 0; i < n; ++i)
    {
      const double t = 2.0 * CV_PI * i / n;
      c.emplace_back(centre.x + static_cast<float>(a * std::cos(t) + rng.uniform(-3.0, 3.0)),
                     centre.y + static_cast<float>(b * std::sin(t) + rng.uniform(-3.0, 3.0)));
    }
  }
  return contours;
}
}  // namespace

TEST(DistanceMapExact, SameFloatsAsDistanceTransformPrecise)
{
  cv::RNG rng(1618);
  DistanceMap map;
  for (int i = 0; i < 250; ++i)
  {
    const cv::Rect roi(rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(1, i % 10 == 0 ? 400 : 160),
                       rng.uniform(1, i % 10 == 0 ? 300 : 160));
    const auto contours = randomContours(rng, roi);
    map.build(contours, roi);
    // The reference: the same rasterisation, then OpenCV's transform of the whole region.
    cv::Mat edges(roi.size(), CV_8UC1, cv::Scalar(255));
    for (const auto& c : contours)
    {
      std::vector<cv::Point> q;
      for (const auto& p : c)
        q.emplace_back(cvRound(p.x) - roi.x, cvRound(p.y) - roi.y);
      if (q.size() == 1)
      {
        if (cv::Rect(0, 0, roi.width, roi.height).contains(q[0]))
          edges.at<uchar>(q[0]) = 0;
      }
      else
        cv::polylines(edges, q, true, cv::Scalar(0), 1, cv::LINE_8);
    }
    if (cv::countNonZero(edges) == roi.area())
    {
      EXPECT_EQ(map.at(roi.x, roi.y), std::numeric_limits<float>::infinity());
      continue;
    }
    cv::Mat reference;
    cv::distanceTransform(edges, reference, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    // Half the pixels read one by one (lazily), then the whole map.
    for (int r = 0; r < roi.height; r += 2)
      for (int c = (r / 2) % 2; c < roi.width; c += 2)
        ASSERT_EQ(map.at(roi.x + c, roi.y + r), reference.at<float>(r, c)) << i << " at " << c << "," << r;
    cv::Mat diff;
    cv::compare(map.distances(), reference, diff, cv::CMP_NE);
    ASSERT_EQ(cv::countNonZero(diff), 0) << i << " " << roi;
  }
}

// DistanceMap draws its contours itself (edges inside the region by Bresenham steps, the others through
// cv::LineIterator's clipping): the same pixels as cv::polylines, on small regions that many edges leave.
TEST(DistanceMapExact, RasterisationIsPolylinesOnRegionsThatClipTheContour)
{
  cv::RNG rng(2718);
  DistanceMap map;
  for (int i = 0; i < 3000; ++i)
  {
    const cv::Rect roi(rng.uniform(-10, 60), rng.uniform(-10, 60), rng.uniform(1, 50), rng.uniform(1, 50));
    std::vector<std::vector<cv::Point2f>> contours(1);
    const int n = rng.uniform(2, 12);
    for (int k = 0; k < n; ++k)
      contours[0].emplace_back(static_cast<float>(rng.uniform(-20.0, 120.0)), static_cast<float>(rng.uniform(-20.0, 120.0)));
    map.build(contours, roi);
    cv::Mat edges(roi.size(), CV_8UC1, cv::Scalar(255));
    std::vector<cv::Point> q;
    for (const auto& p : contours[0])
      q.emplace_back(cvRound(p.x) - roi.x, cvRound(p.y) - roi.y);
    cv::polylines(edges, q, true, cv::Scalar(0), 1, cv::LINE_8);
    if (cv::countNonZero(edges) == roi.area())
    {
      EXPECT_EQ(map.at(roi.x, roi.y), std::numeric_limits<float>::infinity()) << i;
      continue;
    }
    // A pixel is a contour pixel exactly when its distance is 0.
    const cv::Mat& d = map.distances();
    for (int r = 0; r < roi.height; ++r)
      for (int c = 0; c < roi.width; ++c)
        ASSERT_EQ(d.at<float>(r, c) == 0.f, edges.at<uchar>(r, c) == 0) << i << " " << roi << " at " << c << "," << r;
  }
}
