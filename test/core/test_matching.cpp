// Distance map, partial Hausdorff distance (3.10) and the translation search with early rejection and
// early acceptance.
#include <torso_tracker/matching.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace torso_tracker;

namespace
{
const float kInf = std::numeric_limits<float>::infinity();

// Torso-like template: an ellipse outline sampled every ~3 px.
std::vector<cv::Point2f> ellipse(cv::Point2f c, float ax, float ay, int n)
{
  std::vector<cv::Point2f> pts;
  for (int i = 0; i < n; ++i)
  {
    const double a = 2.0 * CV_PI * i / n;
    pts.emplace_back(c.x + ax * static_cast<float>(std::cos(a)), c.y + ay * static_cast<float>(std::sin(a)));
  }
  return pts;
}

// The current frame: the template moved by `d`, with the arc [first, first + removed) missing (its ends
// joined by a straight chord, as an occluder's edge would) and `clutter` random edge pixels in `region`.
std::vector<std::vector<cv::Point2f>> frame(const std::vector<cv::Point2f>& templ, cv::Point2f d, size_t first,
                                            size_t removed, int clutter, const cv::Rect& region, unsigned seed)
{
  std::vector<cv::Point2f> kept;
  for (size_t i = 0; i < templ.size(); ++i)
  {
    const size_t j = (i + first + removed) % templ.size();  // start right after the gap
    if (i < templ.size() - removed)
      kept.push_back(templ[j] + d);
  }
  std::vector<std::vector<cv::Point2f>> contours{kept};
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(region.x, region.x + region.width - 1), uy(region.y, region.y + region.height - 1);
  for (int i = 0; i < clutter; ++i)
    contours.push_back({cv::Point2f(static_cast<float>(ux(rng)), static_cast<float>(uy(rng)))});
  return contours;
}

// Reference: every translation of the window, partialHausdorff each, ties by (distance to predicted, y, x).
MatchResult bruteForce(const DistanceMap& map, const std::vector<cv::Point2f>& model, cv::Point predicted, int r,
                       double fraction)
{
  MatchResult best;
  best.distance = std::numeric_limits<double>::infinity();
  int best_key = std::numeric_limits<int>::max();
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
    {
      const double d = partialHausdorff(map, model, predicted + cv::Point(dx, dy), fraction);
      const int key = dx * dx + dy * dy;
      const cv::Point s = predicted + cv::Point(dx, dy);
      const bool tie_wins = d == best.distance && (key < best_key || (key == best_key && (s.y < best.shift.y ||
                                                                      (s.y == best.shift.y && s.x < best.shift.x))));
      if (d < best.distance || tie_wins)
      {
        best.distance = d;
        best.shift = s;
        best_key = key;
      }
      ++best.evaluated;
    }
  return best;
}
}  // namespace

// ---- rank ---------------------------------------------------------------------------------------

TEST(MatchingRank, IsCeilOfFractionClampedToModel)
{
  EXPECT_EQ(hausdorffRank(0.8, 10), 8u);
  EXPECT_EQ(hausdorffRank(0.7, 10), 7u);   // 0.7 * 10 is 7.000000000000001 in binary
  EXPECT_EQ(hausdorffRank(0.75, 10), 8u);  // ceil(7.5)
  EXPECT_EQ(hausdorffRank(1.0, 5), 5u);
  EXPECT_EQ(hausdorffRank(2.0, 5), 5u);
  EXPECT_EQ(hausdorffRank(0.01, 5), 1u);
  EXPECT_EQ(hausdorffRank(0.0, 5), 1u);
  EXPECT_EQ(hausdorffRank(0.5, 0), 0u);
}

// ---- distance map -------------------------------------------------------------------------------

TEST(MatchingDistanceMap, ReadsEuclideanDistanceToRasterisedContour)
{
  // A segment from (0,10) to (20,10), in an ROI that starts left of the image origin.
  DistanceMap map;
  map.build({{{0, 10}, {20, 10}}}, cv::Rect(-5, 0, 40, 30));
  ASSERT_FALSE(map.empty());
  EXPECT_FLOAT_EQ(map.at(10, 10), 0.f);
  EXPECT_NEAR(map.at(10, 13), 3.0, 1e-3);
  EXPECT_NEAR(map.at(25, 10), 5.0, 1e-3);  // beyond the end: to (20, 10)
  EXPECT_NEAR(map.at(23, 14), 5.0, 1e-3);  // 3-4-5 to the end point
  EXPECT_NEAR(map.at(-5, 10), 5.0, 1e-3);
  // Outside the ROI: +infinity.
  EXPECT_EQ(map.at(35, 10), kInf);
  EXPECT_EQ(map.at(-6, 10), kInf);
  EXPECT_EQ(map.at(10, 30), kInf);
}

TEST(MatchingDistanceMap, SinglePointContourIsAnEdgePixel)
{
  DistanceMap map;
  map.build({{{7, 7}}}, cv::Rect(0, 0, 20, 20));
  EXPECT_FLOAT_EQ(map.at(7, 7), 0.f);
  EXPECT_NEAR(map.at(10, 11), 5.0, 1e-3);
}

TEST(MatchingDistanceMap, RegionWithoutContourIsAllMisses)
{
  DistanceMap map;
  map.build({{{500, 500}, {510, 500}}}, cv::Rect(0, 0, 20, 20));
  EXPECT_FALSE(map.empty());
  EXPECT_EQ(map.at(5, 5), kInf);
  map.build({}, cv::Rect());
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.at(0, 0), kInf);
}

TEST(MatchingDistanceMap, ReusedBuffersGiveSameDistancesAsFreshMap)
{
  const std::vector<std::vector<cv::Point2f>> a{ellipse({50, 50}, 20, 30, 60)};
  const std::vector<std::vector<cv::Point2f>> b{ellipse({60, 40}, 10, 12, 30)};
  DistanceMap reused;
  reused.build(a, cv::Rect(0, 0, 120, 120));  // large first, then a smaller ROI at another place
  reused.build(b, cv::Rect(40, 20, 45, 40));
  DistanceMap fresh;
  fresh.build(b, cv::Rect(40, 20, 45, 40));
  for (int y = 15; y < 65; ++y)
    for (int x = 35; x < 90; ++x)
      ASSERT_EQ(reused.at(x, y), fresh.at(x, y)) << x << "," << y;
  // And growing again after shrinking.
  reused.build(a, cv::Rect(0, 0, 130, 130));
  fresh.build(a, cv::Rect(0, 0, 130, 130));
  EXPECT_EQ(reused.at(50, 50), fresh.at(50, 50));
  EXPECT_EQ(reused.at(129, 129), fresh.at(129, 129));
}

// ---- equation 3.10 ------------------------------------------------------------------------------

TEST(MatchingPartialHausdorff, IsTheKthRankedDistance)
{
  // Contour: the line y = 0. Model points at heights 0..4 have distances 0, 1, 2, 3, 4.
  DistanceMap map;
  map.build({{{-50, 0}, {50, 0}}}, cv::Rect(-60, -10, 120, 30));
  const std::vector<cv::Point2f> model{{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}};
  EXPECT_NEAR(partialHausdorff(map, model, {0, 0}, 0.6), 2.0, 1e-4);  // K = 3
  EXPECT_NEAR(partialHausdorff(map, model, {0, 0}, 1.0), 4.0, 1e-4);  // K = 5: the directed distance (3.9)
  EXPECT_NEAR(partialHausdorff(map, model, {0, 0}, 0.2), 0.0, 1e-4);  // K = 1
  // Shifted up by one: distances 1, 0, 1, 2, 3 -> sorted 0, 1, 1, 2, 3, K = 3 -> 1.
  EXPECT_NEAR(partialHausdorff(map, model, {0, -1}, 0.6), 1.0, 1e-4);
}

TEST(MatchingPartialHausdorff, OutOfRegionPointsAreInfiniteMisses)
{
  DistanceMap map;
  map.build({{{-50, 0}, {50, 0}}}, cv::Rect(-60, -10, 120, 30));
  // (0, 100) is outside the ROI: distances {0, 1, 2, 3, 4, inf}.
  const std::vector<cv::Point2f> model{{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 100}};
  EXPECT_EQ(partialHausdorff(map, model, {0, 0}, 1.0), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(partialHausdorff(map, model, {0, 0}, 0.8), 4.0, 1e-4);  // K = ceil(4.8) = 5
  EXPECT_EQ(partialHausdorff(map, {}, {0, 0}, 0.8), std::numeric_limits<double>::infinity());
}

// ---- translation search -------------------------------------------------------------------------

TEST(MatchingSearch, FindsKnownTranslationUnderClutterAndOcclusion)
{
  const auto templ = ellipse({160, 120}, 20, 30, 52);  // ~3 px spacing
  const cv::Point2f truth(7.4f, -3.6f);
  const cv::Rect region(120, 70, 90, 110);
  // 8 of 52 points (15 %) occluded, 300 clutter pixels (3 % of the region).
  const auto contours = frame(templ, truth, 10, 8, 300, region, 7);
  DistanceMap map;
  map.build(contours, cv::Rect(110, 60, 110, 130));
  const MatchResult m = searchTranslation(map, templ, {0, 0}, 12, 0.8, 1.0);
  EXPECT_LE(std::abs(m.shift.x - truth.x), 1.0) << m.shift;
  EXPECT_LE(std::abs(m.shift.y - truth.y), 1.0) << m.shift;
  EXPECT_LE(m.distance, 1.0);
  // The same with a heavier occlusion (19 %) and more clutter, another seed.
  const auto worse = frame(templ, truth, 30, 10, 600, region, 11);
  map.build(worse, cv::Rect(110, 60, 110, 130));
  const MatchResult w = searchTranslation(map, templ, {0, 0}, 12, 0.8, 1.0);
  EXPECT_LE(std::abs(w.shift.x - truth.x), 1.0) << w.shift;
  EXPECT_LE(std::abs(w.shift.y - truth.y), 1.0) << w.shift;
}

TEST(MatchingSearch, FindsTranslationFromOffsetPrediction)
{
  // Predicted 5 px off in both axes: the true shift (-9, 4) is still within the radius.
  const auto templ = ellipse({100, 100}, 15, 25, 40);
  const auto contours = frame(templ, {-9, 4}, 0, 5, 150, cv::Rect(70, 60, 60, 80), 3);
  DistanceMap map;
  map.build(contours, cv::Rect(60, 50, 80, 100));
  // Accepting only a perfect match: the exact shift.
  const MatchResult exact = searchTranslation(map, templ, {-4, -1}, 8, 0.8, 0.0);
  EXPECT_EQ(exact.shift, cv::Point(-9, 4));
  EXPECT_EQ(exact.distance, 0.0);
  // Accepting within 1 px first stops one pixel short, at (-9, 3) (found by hand: the vertical sides are
  // then 1 px off); the neighbour descent moves on to the exact shift.
  const MatchResult near = searchTranslation(map, templ, {-4, -1}, 8, 0.8, 1.0);
  EXPECT_TRUE(near.early_accepted);
  EXPECT_EQ(near.shift, cv::Point(-9, 4));
  EXPECT_EQ(near.distance, 0.0);
}

TEST(MatchingSearch, EarlyAcceptanceAndExhaustiveSearchAgreeOnDistance)
{
  const auto templ = ellipse({160, 120}, 20, 30, 52);
  const int r = 12;
  const int window = (2 * r + 1) * (2 * r + 1);
  for (const cv::Point2f truth : {cv::Point2f(7, -4), cv::Point2f(7.4f, -3.6f), cv::Point2f(-11, 10)})
  {
    const auto contours = frame(templ, truth, 10, 8, 300, cv::Rect(120, 70, 90, 110), 5);
    DistanceMap map;
    map.build(contours, cv::Rect(110, 60, 110, 130));
    const MatchResult brute = bruteForce(map, templ, {0, 0}, r, 0.8);
    const MatchResult exhaustive = searchTranslation(map, templ, {0, 0}, r, 0.8, 1.0, false);
    const MatchResult accept0 = searchTranslation(map, templ, {0, 0}, r, 0.8, 0.0, true);
    // Early rejection is exact: the exhaustive search is the brute force, ties included.
    EXPECT_EQ(exhaustive.distance, brute.distance) << truth;
    EXPECT_EQ(exhaustive.shift, brute.shift) << truth;
    EXPECT_EQ(exhaustive.evaluated + exhaustive.rejected, window);
    EXPECT_GT(exhaustive.rejected, 0);
    EXPECT_FALSE(exhaustive.early_accepted);
    // Accepting only a perfect match can stop early only at the global minimum.
    EXPECT_EQ(accept0.distance, exhaustive.distance) << truth;
    EXPECT_EQ(accept0.shift, exhaustive.shift) << truth;
    // Accepting within 1 px: a match no worse than 1 px, found with fewer translations.
    const MatchResult accept1 = searchTranslation(map, templ, {0, 0}, r, 0.8, 1.0, true);
    EXPECT_LE(accept1.distance, 1.0);
    EXPECT_GE(accept1.distance, exhaustive.distance);
    EXPECT_TRUE(accept1.early_accepted);
    EXPECT_LT(accept1.evaluated + accept1.rejected, window);
  }
}

TEST(MatchingSearch, IntegerShiftIsAcceptedAtZeroDistanceBeforeTheWindowEnds)
{
  const auto templ = ellipse({160, 120}, 20, 30, 52);
  const auto contours = frame(templ, {7, -4}, 10, 8, 300, cv::Rect(120, 70, 90, 110), 5);
  DistanceMap map;
  map.build(contours, cv::Rect(110, 60, 110, 130));
  const MatchResult m = searchTranslation(map, templ, {0, 0}, 12, 0.8, 0.0, true);
  EXPECT_TRUE(m.early_accepted);
  EXPECT_EQ(m.shift, cv::Point(7, -4));
  EXPECT_EQ(m.distance, 0.0);
  // Nearest first: only translations with |t|^2 <= 65 = 7^2 + 4^2 were visited (213 lattice points).
  EXPECT_LE(m.evaluated + m.rejected, 213);
}

TEST(MatchingSearch, TiesGoToNearestPredictionThenSmallerYThenSmallerX)
{
  const std::vector<cv::Point2f> model{{0, 0}};
  const cv::Rect roi(-10, -10, 21, 21);
  struct Case
  {
    std::vector<std::vector<cv::Point2f>> contours;
    cv::Point expected;
  };
  const Case cases[] = {
      {{{{3, 0}}, {{-3, 0}}}, {-3, 0}},  // same distance, same y: smaller x
      {{{{3, 0}}, {{0, -3}}}, {0, -3}},  // same distance: smaller y
      {{{{2, 0}}, {{-3, 0}}}, {2, 0}},   // nearer to the prediction wins
  };
  for (const Case& c : cases)
  {
    DistanceMap map;
    map.build(c.contours, roi);
    const MatchResult ex = searchTranslation(map, model, {0, 0}, 5, 1.0, 0.0, false);
    const MatchResult early = searchTranslation(map, model, {0, 0}, 5, 1.0, 0.0, true);
    EXPECT_EQ(ex.shift, c.expected);
    EXPECT_EQ(early.shift, c.expected);
    EXPECT_EQ(ex.distance, 0.0);
  }
}

TEST(MatchingSearch, NothingToMatchReportsMinusOne)
{
  DistanceMap map;
  const MatchResult none = searchTranslation(map, {{1, 1}}, {3, 4}, 5, 0.8, 1.0);
  EXPECT_EQ(none.distance, -1.0);
  EXPECT_EQ(none.shift, cv::Point(3, 4));
  EXPECT_EQ(none.evaluated, 0);
  map.build({{{0, 0}, {10, 0}}}, cv::Rect(-5, -5, 20, 20));
  const MatchResult empty_model = searchTranslation(map, {}, {0, 0}, 5, 0.8, 1.0);
  EXPECT_EQ(empty_model.distance, -1.0);
}

TEST(MatchingSearch, ZeroRadiusEvaluatesOnlyThePrediction)
{
  DistanceMap map;
  map.build({{{0, 0}, {10, 0}}}, cv::Rect(-5, -5, 20, 20));
  const MatchResult m = searchTranslation(map, {{2, 3}, {4, 3}}, {0, -3}, 0, 1.0, 0.0, false);
  EXPECT_EQ(m.evaluated + m.rejected, 1);
  EXPECT_EQ(m.shift, cv::Point(0, -3));
  EXPECT_EQ(m.distance, 0.0);
}
