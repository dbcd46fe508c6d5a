// Curve reconstruction (NN-crust) and the Delaunay check of an ordered contour.
#include <torso_tracker/curve_reconstruction.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

using namespace torso_tracker;

namespace
{
// A smooth closed curve (a "peanut") sampled at arc-length `spacing`.
std::vector<cv::Point2f> peanut(double spacing)
{
  std::vector<cv::Point2f> dense;
  for (int i = 0; i < 4000; ++i)
  {
    const double t = 2 * CV_PI * i / 4000;
    const double r = 60 + 18 * std::cos(2 * t);
    dense.emplace_back(160 + r * std::cos(t), 120 + 0.8 * r * std::sin(t));
  }
  std::vector<cv::Point2f> out{dense[0]};
  double acc = 0;
  for (size_t i = 1; i < dense.size(); ++i)
  {
    acc += cv::norm(dense[i] - dense[i - 1]);
    if (acc >= spacing)
    {
      out.push_back(dense[i]);
      acc = 0;
    }
  }
  return out;
}
}  // namespace

TEST(NnCrust, ReconstructsExactlyTheCurveEdgesAtAllowedSpacings)
{
  for (double spacing : {1.0, 2.0, 4.0, 6.0})
  {
    auto pts = peanut(spacing);
    const int n = static_cast<int>(pts.size());
    // Shuffle: the reconstruction gets an unordered sample and must find the order.
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
    std::vector<cv::Point2f> shuffled(n);
    for (int i = 0; i < n; ++i)
      shuffled[perm[i]] = pts[i];
    std::vector<std::pair<int, int>> expected;
    for (int i = 0; i < n; ++i)
      expected.emplace_back(std::minmax(perm[i], perm[(i + 1) % n]));
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(nnCrustEdges(shuffled), expected) << "spacing " << spacing;
    const auto curves = reconstructCurves(shuffled);
    ASSERT_EQ(curves.size(), 1u) << "spacing " << spacing;
    EXPECT_EQ(static_cast<int>(curves[0].size()), n);
  }
}

TEST(NnCrust, TwoSeparateCurvesGiveTwoLoops)
{
  auto a = peanut(3.0);
  auto b = peanut(3.0);
  for (auto& p : b)
    p += cv::Point2f(400, 0);
  a.insert(a.end(), b.begin(), b.end());
  EXPECT_EQ(reconstructCurves(a).size(), 2u);
}

TEST(NnCrust, DegenerateSamplesGiveNoCurveAndDoNotThrow)
{
  EXPECT_TRUE(reconstructCurves({}).empty());
  EXPECT_TRUE(reconstructCurves({{1, 1}}).empty());
  EXPECT_TRUE(reconstructCurves({{1, 1}, {1, 1}, {1, 1}}).empty());
  std::vector<cv::Point2f> line;
  for (int i = 0; i < 50; ++i)
    line.emplace_back(static_cast<float>(i), 2.f * i);
  EXPECT_TRUE(reconstructCurves(line).empty());  // an open chain is not a closed curve
  EXPECT_NO_THROW(reconstructCurves({{0, 0}, {NAN, 1}, {1e30f, 0}, {5, 5}}));
}

TEST(DelaunayCheck, DenseContourEdgesAreAllDelaunayEdges)
{
  EXPECT_EQ(countNonDelaunayEdges(peanut(2.0)), 0);
}

TEST(DelaunayCheck, ASparseSlitMissesDelaunayEdges)
{
  // A thin slit: its two sides are 1 px apart while samples are 20 px apart along them, so the short
  // cross edges are Delaunay and the long side edges are not.
  std::vector<cv::Point2f> slit{{0, 0}, {100, 0}, {100, 100}, {60, 100}, {60, 21}, {40, 21}, {20, 21},
                                {20, 20}, {40, 20}, {60, 20}, {60, 19}, {0, 19}};
  EXPECT_GT(countNonDelaunayEdges(slit), 0);
}
