// Equations 3.5, 3.6, 3.7 and the helpers of the torso model, on windows worked out by hand.
#include <torso_tracker/torso_tracking.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

using namespace torso_tracker;

namespace
{
// The classic textbook window: mean 5, population sigma 2 (squared deviations 9+1+1+1+0+0+4+16 = 32, /8 = 4).
const std::vector<double> kWindow{2, 4, 4, 4, 5, 5, 7, 9};
const double kSem = 2.0 / std::sqrt(8.0);  // 0.707107

// Closed polygon with axis-parallel edges, sampled every `step` px along them.
std::vector<std::vector<cv::Point2f>> polygonContour(const std::vector<cv::Point2f>& corners, float step)
{
  std::vector<cv::Point2f> c;
  for (size_t i = 0; i < corners.size(); ++i)
  {
    const cv::Point2f a = corners[i], b = corners[(i + 1) % corners.size()];
    const float len = static_cast<float>(cv::norm(b - a));
    for (float s = 0; s < len; s += step)
      c.push_back(a + (b - a) * (s / len));
  }
  return {c};
}

std::vector<std::vector<cv::Point2f>> rectangleContour(float x0, float y0, float x1, float y1, float step)
{
  return polygonContour({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, step);
}
}  // namespace

// ---- equation 3.5 ------------------------------------------------------------------------------

TEST(TorsoModelSem, MatchesHandComputedWindow)
{
  // sigma = 2, m = 8: SEM = 2 / sqrt(8).
  EXPECT_NEAR(standardErrorOfMean(kWindow), kSem, 1e-12);
}

TEST(TorsoModelSem, UsesPopulationDeviation)
{
  // {1, 3}: population sigma 1 (sample sigma would be sqrt 2), m = 2: SEM = 1 / sqrt(2).
  EXPECT_NEAR(standardErrorOfMean({1.0, 3.0}), 1.0 / std::sqrt(2.0), 1e-12);
}

TEST(TorsoModelSem, SingleOrEmptyWindowHasZeroError)
{
  EXPECT_EQ(standardErrorOfMean({42.0}), 0.0);
  EXPECT_EQ(standardErrorOfMean({}), 0.0);
}

// ---- equation 3.6 ------------------------------------------------------------------------------

TEST(TorsoModelAreaConfidence, InsideToleranceScoresOneMinusSemOverMean)
{
  // |6 - 5| = 1 <= 1 * 2: ac = 1 - 0.707107 / 5 = 0.858579.
  EXPECT_NEAR(areaConfidence(6.0, kWindow, 1.0), 1.0 - kSem / 5.0, 1e-12);
  EXPECT_NEAR(areaConfidence(6.0, kWindow, 1.0), 0.858579, 1e-6);
  // The score is the window's, not the distance to the mean: the mean itself scores the same.
  EXPECT_NEAR(areaConfidence(5.0, kWindow, 1.0), 0.858579, 1e-6);
}

TEST(TorsoModelAreaConfidence, OutsideToleranceScoresZero)
{
  EXPECT_EQ(areaConfidence(10.0, kWindow, 1.0), 0.0);  // |10 - 5| = 5 > 2
  EXPECT_EQ(areaConfidence(0.0, kWindow, 1.0), 0.0);
}

TEST(TorsoModelAreaConfidence, ExactlyOnToleranceBoundaryIsAccepted)
{
  // t = 1: band [3, 7]; both ends are exact in binary and inclusive.
  EXPECT_NEAR(areaConfidence(7.0, kWindow, 1.0), 0.858579, 1e-6);
  EXPECT_NEAR(areaConfidence(3.0, kWindow, 1.0), 0.858579, 1e-6);
  EXPECT_EQ(areaConfidence(7.001, kWindow, 1.0), 0.0);
  EXPECT_EQ(areaConfidence(2.999, kWindow, 1.0), 0.0);
  // t = 0.5: band [4, 6].
  EXPECT_GT(areaConfidence(6.0, kWindow, 0.5), 0.0);
  EXPECT_EQ(areaConfidence(6.01, kWindow, 0.5), 0.0);
  // t = 2: band [1, 9].
  EXPECT_GT(areaConfidence(9.0, kWindow, 2.0), 0.0);
  EXPECT_EQ(areaConfidence(9.01, kWindow, 2.0), 0.0);
}

TEST(TorsoModelAreaConfidence, ZeroSigmaWindowAcceptsOnlyItsMeanWithoutFloor)
{
  // Literal 3.6 with sigma = 0: the band is the single point mu, SEM = 0 so ac = 1 there.
  EXPECT_EQ(areaConfidence(50.0, {50, 50, 50}, 1.0), 1.0);
  EXPECT_EQ(areaConfidence(50.5, {50, 50, 50}, 1.0), 0.0);
  // A window of one frame is the same case.
  EXPECT_EQ(areaConfidence(100.0, {100}, 1.0), 1.0);
  EXPECT_EQ(areaConfidence(100.1, {100}, 1.0), 0.0);
}

TEST(TorsoModelAreaConfidence, SigmaFloorOpensBandForWindowOfOne)
{
  // Floor 0.1: sigma = 10 for {100}: band [90, 110], SEM = 10 / 1: ac = 1 - 10/100 = 0.9.
  EXPECT_NEAR(areaConfidence(109.0, {100}, 1.0, 0.1), 0.9, 1e-12);
  EXPECT_NEAR(areaConfidence(91.0, {100}, 1.0, 0.1), 0.9, 1e-12);
  EXPECT_EQ(areaConfidence(111.0, {100}, 1.0, 0.1), 0.0);
  // Four equal frames: SEM = 10 / 2 = 5: ac = 0.95; the confidence grows with the evidence.
  EXPECT_NEAR(areaConfidence(105.0, {100, 100, 100, 100}, 1.0, 0.1), 0.95, 1e-12);
}

TEST(TorsoModelAreaConfidence, SigmaFloorLeavesWideWindowUnchanged)
{
  // sigma = 2 already exceeds 0.1 * 5 = 0.5.
  EXPECT_EQ(areaConfidence(6.0, kWindow, 1.0, 0.1), areaConfidence(6.0, kWindow, 1.0));
  EXPECT_EQ(areaConfidence(7.5, kWindow, 1.0, 0.1), 0.0);
  EXPECT_EQ(kAreaSigmaFloor, 0.1);
}

TEST(TorsoModelAreaConfidence, ZeroMeanWindowConfirmsNothing)
{
  // mu = 0: 1 - SEM/mu is undefined; decided: 0, even for an area of 0.
  EXPECT_EQ(areaConfidence(0.0, {0, 0}, 1.0), 0.0);
  EXPECT_EQ(areaConfidence(5.0, {0, 0}, 1.0, 0.1), 0.0);
}

TEST(TorsoModelAreaConfidence, EmptyWindowAcceptsAndInvalidAreaRejects)
{
  EXPECT_EQ(areaConfidence(123.0, {}, 1.0), 1.0);
  EXPECT_EQ(areaConfidence(std::numeric_limits<double>::quiet_NaN(), kWindow, 1.0), 0.0);
  EXPECT_EQ(areaConfidence(-1.0, {0, 0, 1}, 100.0), 0.0);
}

// ---- equation 3.7 ------------------------------------------------------------------------------

TEST(TorsoModelWeightedBox, EqualWeightsAverageTheCorners)
{
  // Corners (0,0)-(10,10) and (10,20)-(20,30); the zero-weight box must not count.
  const std::vector<cv::Rect2f> boxes{{0, 0, 10, 10}, {10, 20, 10, 10}, {4, 4, 2, 2}};
  const cv::Rect2f b = weightedBox(boxes, {1, 1, 0});
  EXPECT_FLOAT_EQ(b.x, 5);
  EXPECT_FLOAT_EQ(b.y, 10);
  EXPECT_FLOAT_EQ(b.width, 10);
  EXPECT_FLOAT_EQ(b.height, 10);
}

TEST(TorsoModelWeightedBox, WeightsAreNormalisedToSumToOne)
{
  // Weights {2, 1, 1}, s = 1/4: mnx = (0*2 + 10 + 4)/4 = 3.5, mny = (0 + 20 + 4)/4 = 6,
  // mxx = (10*2 + 20 + 6)/4 = 11.5, mxy = (10*2 + 30 + 6)/4 = 14: box (3.5, 6, 8, 8).
  const std::vector<cv::Rect2f> boxes{{0, 0, 10, 10}, {10, 20, 10, 10}, {4, 4, 2, 2}};
  const cv::Rect2f b = weightedBox(boxes, {2, 1, 1});
  EXPECT_FLOAT_EQ(b.x, 3.5f);
  EXPECT_FLOAT_EQ(b.y, 6.f);
  EXPECT_FLOAT_EQ(b.width, 8.f);
  EXPECT_FLOAT_EQ(b.height, 8.f);
  // Scaling every weight changes nothing (s absorbs it).
  const cv::Rect2f c = weightedBox(boxes, {0.2, 0.1, 0.1});
  EXPECT_NEAR(c.x, 3.5, 1e-5);
  EXPECT_NEAR(c.height, 8.0, 1e-5);
}

TEST(TorsoModelWeightedBox, AllZeroWeightsGiveEmptyBoxAndNegativeCountAsZero)
{
  const std::vector<cv::Rect2f> boxes{{0, 0, 10, 10}, {10, 20, 10, 10}};
  EXPECT_TRUE(weightedBox(boxes, {0, 0}).empty());
  EXPECT_TRUE(weightedBox({}, {}).empty());
  const cv::Rect2f b = weightedBox(boxes, {-5, 1});
  EXPECT_FLOAT_EQ(b.x, 10);
  EXPECT_FLOAT_EQ(b.y, 20);
  EXPECT_THROW(weightedBox(boxes, {1}), std::invalid_argument);
}

// ---- combine rule (4.4.3.1, 4.6.2) -------------------------------------------------------------

TEST(TorsoModelCombine, SumsAreasUnitesBoxesAndSamples)
{
  Segment a, b;
  a.area = 300;
  a.box = {0, 0, 10, 30};
  a.centroid = {5, 15};
  a.samples = {{0, 0}, {10, 30}};
  a.ball_radius = 4;
  b.area = 100;
  b.box = {5, 30, 10, 10};
  b.centroid = {10, 35};
  b.samples = {{15, 40}};
  const Segment c = combineSegments(a, b);
  EXPECT_EQ(c.area, 400);
  EXPECT_FLOAT_EQ(c.box.x, 0);
  EXPECT_FLOAT_EQ(c.box.y, 0);
  EXPECT_FLOAT_EQ(c.box.width, 15);
  EXPECT_FLOAT_EQ(c.box.height, 40);
  ASSERT_EQ(c.samples.size(), 3u);
  // Area-weighted: x = (5*300 + 10*100)/400 = 6.25, y = (15*300 + 35*100)/400 = 20.
  EXPECT_FLOAT_EQ(c.centroid.x, 6.25f);
  EXPECT_FLOAT_EQ(c.centroid.y, 20.f);
  EXPECT_FLOAT_EQ(c.ball_radius, 4);
}

// ---- torso vertices, drift correction (4.6.3), regression (4.4.3.2) ----------------------------

TEST(TorsoModelVertices, InsideTestIncludesTheBoxEdges)
{
  const std::vector<std::vector<cv::Point2f>> contours{{{0, 0}, {10, 5}, {10.01f, 5}, {5, 10}}, {{3, 3}}};
  const auto v = verticesInBox(contours, cv::Rect2f(0, 0, 10, 10));
  ASSERT_EQ(v.size(), 4u);  // (10.01, 5) is outside
  EXPECT_EQ(v[1], cv::Point2f(10, 5));
  EXPECT_EQ(v[3], cv::Point2f(3, 3));
}

TEST(TorsoModelDrift, ShiftsHalfTheGapToTheContour)
{
  // Contour: rectangle [100, 200] x [50, 150]. Box [94, 194] x [54, 154] (6 px left, 4 px low).
  // Inside the box: the left side (vertical, x = 100, left half) and the bottom side (horizontal,
  // y = 150, bottom half). Gaps: left 100 - 94 = +6, right none (0) -> dx = 3; top none (0),
  // bottom 150 - 154 = -4 -> dy = -2. New box [97, 197] x [52, 152]: half the error remains.
  const auto contour = rectangleContour(100, 50, 200, 150, 2);
  const cv::Rect2f b = driftCorrection(cv::Rect2f(94, 54, 100, 100), contour);
  EXPECT_NEAR(b.x, 97.0, 1e-4);
  EXPECT_NEAR(b.y, 52.0, 1e-4);
  EXPECT_FLOAT_EQ(b.width, 100);
  EXPECT_FLOAT_EQ(b.height, 100);
}

TEST(TorsoModelDrift, ShoulderLineCrossingTheSideIsNotTakenForTheSide)
{
  // The rectangle [100, 200] x [50, 150] with a bar [60, 100] x [50, 60] out to the left at the top (a
  // shoulder). Box [94, 194] x [50, 150], 6 px left. The bar's bottom edge (y = 60) runs into the box up
  // to x = 94, but it is horizontal: the left gap is still the side's, +6 -> dx = 3. Vertically the box
  // is right: top gap 50 - 50 = 0, bottom 150 - 150 = 0 -> dy = 0.
  const auto contour = polygonContour({{60, 50}, {200, 50}, {200, 150}, {100, 150}, {100, 60}, {60, 60}}, 2);
  const cv::Rect2f b = driftCorrection(cv::Rect2f(94, 50, 100, 100), contour);
  EXPECT_NEAR(b.x, 97.0, 1e-4);
  EXPECT_NEAR(b.y, 50.0, 1e-4);
}

TEST(TorsoModelDrift, AlignedBoxAndEmptyBoxStayPut)
{
  const auto contour = rectangleContour(100, 50, 200, 150, 2);
  const cv::Rect2f aligned = driftCorrection(cv::Rect2f(100, 50, 100, 100), contour);
  EXPECT_NEAR(aligned.x, 100.0, 1e-4);
  EXPECT_NEAR(aligned.y, 50.0, 1e-4);
  // No contour vertex inside (the box is inside the rectangle, away from its sides): no evidence.
  const cv::Rect2f inner = driftCorrection(cv::Rect2f(120, 70, 20, 20), contour);
  EXPECT_EQ(inner, cv::Rect2f(120, 70, 20, 20));
}

TEST(TorsoModelRegression, SteadyMotionHasNoLag)
{
  // x0 = 2t: the line through (0,0), (1,2), (2,4) at t = 2 is 4 (a mean would say 2).
  const cv::Rect2f r = regressBox({0, 1, 2}, {{0, 10, 5, 5}, {2, 10, 5, 5}, {4, 10, 5, 5}}, 2.0);
  EXPECT_NEAR(r.x, 4.0, 1e-5);
  EXPECT_NEAR(r.y, 10.0, 1e-5);
  EXPECT_NEAR(r.width, 5.0, 1e-5);
}

TEST(TorsoModelRegression, NoisySeriesMatchesHandFit)
{
  // x0 = {0, 3, 4} at t = {0, 1, 2}: mean 7/3, slope ((-1)(-7/3) + 0 + (1)(5/3)) / 2 = 2;
  // at t = 2: 7/3 + 2 = 13/3. Width constant 5, so x1 = x0 + 5 and the width stays 5.
  const cv::Rect2f r = regressBox({0, 1, 2}, {{0, 0, 5, 5}, {3, 0, 5, 5}, {4, 0, 5, 5}}, 2.0);
  EXPECT_NEAR(r.x, 13.0 / 3.0, 1e-5);
  EXPECT_NEAR(r.width, 5.0, 1e-5);
}

TEST(TorsoModelRegression, EqualStampsGiveTheMean)
{
  const cv::Rect2f r = regressBox({3, 3}, {{0, 0, 4, 4}, {2, 2, 4, 4}}, 3.0);
  EXPECT_NEAR(r.x, 1.0, 1e-6);
  EXPECT_NEAR(r.y, 1.0, 1e-6);
  EXPECT_TRUE(regressBox({}, {}, 0.0).empty());
  EXPECT_THROW(regressBox({1}, {}, 0.0), std::invalid_argument);
}

// ---- body-proportion box (TrackerMethod::Improved) ----------------------------------------------------------

namespace
{
Segment ballSegment(cv::Rect2f core, cv::Point2f ball, float radius, double area)
{
  Segment s;
  s.area = area;
  s.box = core;
  s.core_box = core;
  s.centroid = cv::Point2f(core.x + 0.5f * core.width, core.y + 0.5f * core.height);
  s.ball_center = ball;
  s.ball_radius = radius;
  return s;
}

// A figure 100 px tall (y 0..100) whose contour's top is at y = 0 over x 40..60 (the head).
Segmentation proportionFigure()
{
  Segmentation seg;
  seg.contours = polygonContour({{40, 0}, {60, 0}, {60, 10}, {70, 10}, {70, 100}, {30, 100}, {30, 10}, {40, 10}}, 1.f);
  seg.segments.push_back(ballSegment({30, 10, 40, 60}, {50, 30}, 10.f, 2400));
  return seg;
}
}  // namespace

TEST(TorsoModelProportion, SpansTheFigureHeightFractionsAndCapsTheWidthAtTheBall)
{
  TrackerParams p;  // half width 1.05 r, bottom 0.48 H
  p.torso_top = 0.18;  // the worked values below (the default is 0.175)
  p.run_weight = 0.0;
  int index = -1;
  const cv::Rect2f b = bodyProportionBox(proportionFigure(), p, &index);
  EXPECT_EQ(index, 0);
  EXPECT_NEAR(b.y, 18.f, 1e-4);
  EXPECT_NEAR(b.y + b.height, 48.f, 1e-4);
  EXPECT_NEAR(b.width, 21.f, 1e-4);  // 2 * 1.05 * 10 < the core's 40
  EXPECT_NEAR(b.x + 0.5f * b.width, 50.f, 1e-4);  // centred on the core box
}

namespace
{
// proportionFigure turned by `degrees` about its ball (50, 30), its top towards +x, with the body axis the
// segmentation would measure.
Segmentation leaningProportionFigure(float degrees)
{
  Segmentation seg = proportionFigure();
  const float a = degrees * static_cast<float>(CV_PI) / 180.f, c = std::cos(a), s = std::sin(a);
  for (auto& contour : seg.contours)
    for (auto& p : contour)
    {
      const cv::Point2f d = p - cv::Point2f(50.f, 30.f);
      p = cv::Point2f(50.f + c * d.x - s * d.y, 30.f + s * d.x + c * d.y);
    }
  seg.body_axis = cv::Point2f(s, -c);
  seg.body_elongation = 3.f;
  return seg;
}
}  // namespace

TEST(TorsoModelProportion, ALeaningBodyIsBoxedAlongItsAxis)
{
  TrackerParams p;  // lean_min_angle 25
  p.torso_top = 0.18;
  p.run_weight = 0.0;
  // Upright frame: x 50 -+ 10.5 (centred on the ball, the cap), y 18..48; its corners turned by 40 degrees
  // about (50, 30): (49.67, 14.06), (65.76, 27.56), (30.39, 37.04), (46.47, 50.54).
  int index = -1;
  const cv::Rect2f b = bodyProportionBox(leaningProportionFigure(40.f), p, &index);
  EXPECT_EQ(index, 0);
  EXPECT_NEAR(b.x, 30.39f, 0.02f);
  EXPECT_NEAR(b.y, 14.06f, 0.02f);
  EXPECT_NEAR(b.x + b.width, 65.76f, 0.02f);
  EXPECT_NEAR(b.y + b.height, 50.54f, 0.02f);
}

TEST(TorsoModelProportion, ASlightLeanOrARoundThickPartKeepsTheUprightBox)
{
  TrackerParams p;
  p.run_weight = 0.0;
  TrackerParams never = p;
  never.lean_min_angle = 90.0;
  const Segmentation slight = leaningProportionFigure(20.f);  // under lean_min_angle
  const cv::Rect2f upright = bodyProportionBox(slight, never);
  const cv::Rect2f b = bodyProportionBox(slight, p);
  EXPECT_EQ(b, upright);
  Segmentation round = leaningProportionFigure(40.f);
  round.body_elongation = 1.2f;
  EXPECT_EQ(bodyProportionBox(round, p), bodyProportionBox(round, never));
}

TEST(TorsoModelProportion, NarrowCoreBoxKeepsItsOwnWidth)
{
  Segmentation seg = proportionFigure();
  seg.segments[0].core_box = cv::Rect2f(45, 10, 12, 60);
  seg.segments[0].box = seg.segments[0].core_box;
  TrackerParams p;
  p.run_weight = 0.0;
  const cv::Rect2f b = bodyProportionBox(seg, p);
  EXPECT_NEAR(b.width, 12.f, 1e-4);
  EXPECT_NEAR(b.x, 45.f, 1e-4);
}

TEST(TorsoModelProportion, ChoosesTheThickestSegmentNotTheLargest)
{
  Segmentation seg = proportionFigure();
  // A fused leg segment, larger in area but thin: its ball is small.
  seg.segments.insert(seg.segments.begin(), ballSegment({0, 50, 30, 50}, {15, 80}, 6.f, 3000));
  int index = -1;
  const cv::Rect2f b = bodyProportionBox(seg, TrackerParams(), &index);
  EXPECT_EQ(index, 1);
  EXPECT_NEAR(b.x + 0.5f * b.width, 50.f, 1e-4);
}

TEST(TorsoModelProportion, RaisedArmsBesideTheHeadDoNotMoveTheTop)
{
  Segmentation seg = proportionFigure();
  const cv::Rect2f before = bodyProportionBox(seg, TrackerParams());
  // Two raised hands 30 px above the head, 15 px beside the ball's column (beyond 0.5 r = 5 px).
  seg.contours.push_back(rectangleContour(30, -30, 34, 0, 1.f)[0]);
  seg.contours.push_back(rectangleContour(66, -30, 70, 0, 1.f)[0]);
  const cv::Rect2f after = bodyProportionBox(seg, TrackerParams());
  EXPECT_EQ(before, after);
  // A band wide enough to take them in does not either: background lies between them and the head.
  TrackerParams wide;
  wide.head_band = 2.0;
  EXPECT_EQ(bodyProportionBox(seg, wide), bodyProportionBox(proportionFigure(), wide));
}

TEST(TorsoModelProportion, HandsRaisedRightAboveTheHeadDoNotMoveTheTopAHatDoes)
{
  const cv::Rect2f before = bodyProportionBox(proportionFigure(), TrackerParams());
  // Hands 5 px above the head, in the ball's column: the figure ends at the head going up from the ball.
  Segmentation hands = proportionFigure();
  hands.contours.push_back(rectangleContour(44, -30, 56, -5, 1.f)[0]);
  EXPECT_EQ(bodyProportionBox(hands, TrackerParams()), before);
  // A hat on the head (its contour joined to the head's) is part of the figure above the ball: the top moves up.
  Segmentation hat;
  hat.contours = polygonContour({{40, -20}, {60, -20}, {60, 10}, {70, 10}, {70, 100}, {30, 100}, {30, 10}, {40, 10}}, 1.f);
  hat.segments = proportionFigure().segments;
  EXPECT_LT(bodyProportionBox(hat, TrackerParams()).y, before.y - 1.f);
}

TEST(TorsoModelProportion, NoBallOrNoContourGivesAnEmptyBox)
{
  Segmentation seg = proportionFigure();
  seg.segments[0].ball_radius = 0.f;
  int index = 7;
  EXPECT_EQ(bodyProportionBox(seg, TrackerParams(), &index).area(), 0.f);
  EXPECT_EQ(index, -1);
  Segmentation none;
  EXPECT_EQ(bodyProportionBox(none, TrackerParams(), &index).area(), 0.f);
}

TEST(TorsoModelProportion, RowRunsPullTheSidesTowardsTheSilhouette)
{
  // The body below the head is 40 px wide (x 30..70); the ball caps the box at 21 px (39.5..60.5).
  TrackerParams p;
  p.torso_top = 0.18;
  p.run_weight = 1.0;
  cv::Rect2f b = bodyProportionBox(proportionFigure(), p);
  EXPECT_NEAR(b.x, 30.f, 1e-3);
  EXPECT_NEAR(b.x + b.width, 70.f, 1e-3);
  p.run_weight = 0.5;  // half-way between the capped box and the runs
  b = bodyProportionBox(proportionFigure(), p);
  EXPECT_NEAR(b.x, 34.75f, 1e-3);
  EXPECT_NEAR(b.x + b.width, 65.25f, 1e-3);
  EXPECT_NEAR(b.y, 18.f, 1e-4);  // the rows are untouched
}

TEST(TorsoModelProportion, RunQuantileIgnoresAFewRowsWidenedByAnArm)
{
  // An arm touching the torso's right side over 5 of the box's 31 rows widens those rows' runs to x = 90;
  // the 0.7 quantile of the right ends is still the torso's side.
  Segmentation seg = proportionFigure();
  seg.contours = polygonContour({{40, 0}, {60, 0}, {60, 10}, {70, 10}, {70, 20}, {90, 20}, {90, 25}, {70, 25},
                                 {70, 100}, {30, 100}, {30, 10}, {40, 10}},
                                1.f);
  TrackerParams p;
  p.run_weight = 1.0;
  const cv::Rect2f b = bodyProportionBox(seg, p);
  EXPECT_NEAR(b.x + b.width, 70.f, 1e-3);
  p.run_quantile = 1.0;  // the outermost end takes the arm in
  EXPECT_NEAR(bodyProportionBox(seg, p).br().x, 90.f, 1e-3);
}

TEST(StandingHeight, AFigureBendingItsKneesIsMeasuredAgainstTheHeightItStoodAt)
{
  StandingHeight s;
  EXPECT_FLOAT_EQ(s.update(20.f, 220.f, 70.f, 0.04f), 200.f);  // standing: 200 px, feet at 220, ball at 70
  // Squatting: the head comes down 60 px, the ball 50 px, the feet stay (within 0.04 x 200 = 8 px).
  EXPECT_FLOAT_EQ(s.update(80.f, 222.f, 120.f, 0.04f), 200.f);
  // Up again: its own height.
  EXPECT_FLOAT_EQ(s.update(21.f, 220.f, 71.f, 0.04f), 199.f);
}

TEST(StandingHeight, FeetThatMoveHandsThatComeDownOrAStrideKeepTheFiguresOwnHeight)
{
  StandingHeight walking_away;
  walking_away.update(20.f, 220.f, 70.f, 0.04f);
  EXPECT_FLOAT_EQ(walking_away.update(40.f, 200.f, 80.f, 0.04f), 160.f);  // the feet rose 20 px (> 8)
  StandingHeight hands;
  hands.update(0.f, 220.f, 70.f, 0.04f);  // hands over the head set the top
  EXPECT_FLOAT_EQ(hands.update(30.f, 220.f, 70.f, 0.04f), 190.f);  // hands down: the ball did not move
  StandingHeight stride;
  stride.update(20.f, 220.f, 70.f, 0.04f);
  EXPECT_FLOAT_EQ(stride.update(30.f, 220.f, 80.f, 0.04f), 190.f);  // 5 % shorter: under the 8 % of a bend
  StandingHeight off;
  off.update(20.f, 220.f, 70.f, 0.f);
  EXPECT_FLOAT_EQ(off.update(80.f, 220.f, 120.f, 0.f), 140.f);  // tolerance 0: off
}

TEST(TorsoModelProportion, AStandingHeightLowersTheBoxOfABendingFigure)
{
  // The stick figure's own box, then the same figure measured against a 1.5 x taller standing height: the box
  // starts at the same top plus torso_top of the taller height, and is 1.5 x as tall.
  const Segmentation seg = proportionFigure();
  TrackerParams p;
  cv::Vec3f own(0.f, 0.f, 0.f);
  const cv::Rect2f a = bodyProportionBox(seg, p, nullptr, FigureHeight{0.f, &own});
  const float h = own[1] - own[0];
  ASSERT_GT(h, 0.f);
  const cv::Rect2f b = bodyProportionBox(seg, p, nullptr, FigureHeight{1.5f * h, nullptr});
  EXPECT_NEAR(a.y, own[0] + static_cast<float>(p.torso_top) * h, 0.5f);
  EXPECT_NEAR(b.y, own[0] + static_cast<float>(p.torso_top) * 1.5f * h, 0.5f);
  EXPECT_NEAR(b.height, 1.5f * a.height, 0.5f);
}
