// Flow discretization and segmentation: flow properties, segment adjacency, known shapes.
#include "shapes.hpp"

#include <torso_tracker/contour_sampling.hpp>
#include <torso_tracker/flow_segmentation.hpp>
#include <torso_tracker/pipeline.hpp>
#include <torso_tracker/preprocessing.hpp>

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

using namespace torso_tracker;

namespace
{
std::vector<cv::Point2f> ellipseLoop(cv::Point2f c, float a, float b, int n, float wobble = 0.f, unsigned seed = 1)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-wobble, wobble);
  std::vector<cv::Point2f> pts;
  for (int i = 0; i < n; ++i)
  {
    const double t = 2 * CV_PI * i / n;
    pts.emplace_back(c.x + (a + u(rng)) * static_cast<float>(std::cos(t)),
                     c.y + (b + u(rng)) * static_cast<float>(std::sin(t)));
  }
  return pts;
}

std::vector<cv::Point2f> figureLoop(const cv::Mat& mask, double spacing = 3.0)
{
  const PreprocessResult pre = preprocess(mask, PreprocessParams());
  SamplingParams s;
  s.spacing = spacing;
  return sampleContour(pre.outer_contour, s);
}

bool isObtuse(const FlowTriangle& t)
{
  for (int i = 0; i < 3; ++i)
  {
    const cv::Point2f a = t.p[(i + 1) % 3] - t.p[i], b = t.p[(i + 2) % 3] - t.p[i];
    if (a.dot(b) < 0.f)
      return true;
  }
  return false;
}

// Checks the [MATH] properties of the discrete flow (algorithms.md 1.2).
void expectFlowProperties(const FlowDiscretization& flow)
{
  const int n = static_cast<int>(flow.triangles.size());
  ASSERT_GT(n, 0);
  EXPECT_EQ(flow.cycles_broken, 0);
  for (int i = 0; i < n; ++i)
  {
    const FlowTriangle& t = flow.triangles[i];
    if (t.successor < 0)
      continue;
    // The successor is a neighbour, and only obtuse triangles flow.
    EXPECT_TRUE(t.successor == t.neighbor[0] || t.successor == t.neighbor[1] || t.successor == t.neighbor[2]);
    EXPECT_TRUE(isObtuse(t));
    // Circumradius never decreases along the flow (equal only for cocircular quadruples).
    EXPECT_GE(flow.triangles[t.successor].radius, t.radius * (1 - 1e-4)) << "triangle " << i;
  }
  // No cycles: every chain reaches its root, a sink, within n steps.
  for (int i = 0; i < n; ++i)
  {
    int cur = i, steps = 0;
    while (flow.triangles[cur].successor >= 0 && steps <= n)
    {
      cur = flow.triangles[cur].successor;
      ++steps;
    }
    EXPECT_LE(steps, n);
    EXPECT_EQ(cur, flow.triangles[i].root);
  }
}
}  // namespace

TEST(FlowDiscretization, RandomSamplesHaveOneSuccessorIncreasingRadiusAndNoCycles)
{
  for (unsigned seed = 1; seed <= 5; ++seed)
  {
    const auto loop = ellipseLoop({100, 100}, 60, 35, 120, 6.f, seed);
    expectFlowProperties(discretizeFlow({loop}));
  }
}

TEST(FlowDiscretization, FigureSamplesHaveOneSuccessorIncreasingRadiusAndNoCycles)
{
  expectFlowProperties(discretizeFlow({figureLoop(test::stickFigure())}));
  expectFlowProperties(discretizeFlow({figureLoop(test::dumbbell(), 2.0)}));
}

TEST(FlowDiscretization, InsideTrianglesOfASimplePolygonAreNMinusTwo)
{
  const auto loop = figureLoop(test::stickFigure());
  const FlowDiscretization flow = discretizeFlow({loop});
  EXPECT_EQ(flow.missing_edges, 0);
  EXPECT_EQ(flow.triangles.size(), loop.size() - 2);
}

TEST(FlowDiscretization, RawSegmentAdjacencyOfASimplePolygonIsATreeWithOneChordPerPair)
{
  const FlowDiscretization flow = discretizeFlow({figureLoop(test::stickFigure())});
  std::map<std::pair<int, int>, int> chords;
  std::set<int> roots;
  for (size_t i = 0; i < flow.triangles.size(); ++i)
  {
    const auto& t = flow.triangles[i];
    roots.insert(t.root);
    for (int j : t.neighbor)
      if (j > static_cast<int>(i) && flow.triangles[j].root != t.root)
        ++chords[std::minmax(t.root, flow.triangles[j].root)];
  }
  ASSERT_GT(roots.size(), 1u);
  for (const auto& [pair, count] : chords)
    EXPECT_EQ(count, 1) << "segments " << pair.first << " and " << pair.second;
  // A connected graph with #edges = #nodes - 1 is a tree.
  EXPECT_EQ(chords.size(), roots.size() - 1);
}

TEST(FlowSegmentation, DumbbellSplitsIntoTwoDiscsAndTheBar)
{
  PipelineParams thesis;
  thesis.segmentation.merge_rule = MergeRule::BallDistance;  // the Narrowing rule keeps parts above 30 % whole
  Pipeline pipeline(thesis);
  const Segmentation seg = pipeline.segment(test::dumbbell());
  ASSERT_EQ(seg.segments.size(), 3u);
  // Two discs of equal area first, then the bar between them.
  EXPECT_NEAR(seg.segments[0].area, seg.segments[1].area, 0.02 * seg.segments[0].area);
  EXPECT_NEAR(seg.segments[0].ball_radius, 40.0, 1.5);
  EXPECT_NEAR(seg.segments[2].centroid.x, 160.0, 3.0);
  EXPECT_NEAR(seg.segments[2].centroid.y, 120.0, 3.0);
  const float xs[2] = {seg.segments[0].centroid.x, seg.segments[1].centroid.x};
  EXPECT_NEAR(std::min(xs[0], xs[1]), 90.0, 3.0);
  EXPECT_NEAR(std::max(xs[0], xs[1]), 230.0, 3.0);
}

TEST(FlowSegmentation, StickFigureGivesSixSegmentsWithTheTorsoLargest)
{
  Pipeline pipeline;
  const Segmentation seg = pipeline.segment(test::stickFigure());
  ASSERT_EQ(seg.segments.size(), 6u);
  const Segment& torso = seg.segments[0];
  EXPECT_NEAR(torso.centroid.x, 160.0, 3.0);
  EXPECT_NEAR(torso.centroid.y, 110.0, 5.0);
  EXPECT_NEAR(torso.ball_radius, 28.0, 3.0);
  // The others are head (above), two arms (left/right), two legs (below).
  int head = 0, arms = 0, legs = 0;
  for (size_t i = 1; i < seg.segments.size(); ++i)
  {
    const cv::Point2f c = seg.segments[i].centroid;
    if (c.y < 65 && std::abs(c.x - 160) < 10)
      ++head;
    else if (c.y > 150)
      ++legs;
    else if (std::abs(c.x - 160) > 35)
      ++arms;
  }
  EXPECT_EQ(head, 1);
  EXPECT_EQ(arms, 2);
  EXPECT_EQ(legs, 2);
}

TEST(FlowSegmentation, SegmentAreasSumToThePolygonAreaWithinOnePercent)
{
  for (const cv::Mat& mask : {test::stickFigure(), test::dumbbell()})
  {
    const auto loop = figureLoop(mask);
    const Segmentation seg = segmentCurves({loop}, SegmentationParams());
    double sum = 0.0;
    for (const auto& s : seg.segments)
      sum += s.area;
    const double polygon = std::abs(cv::contourArea(loop));
    EXPECT_NEAR(sum, polygon, 0.01 * polygon);
    EXPECT_NEAR(seg.figure_area, polygon, 0.01 * polygon);
  }
}

TEST(FlowSegmentation, OutlinesAreClosedPolygonsCoveringTheSegmentArea)
{
  Pipeline pipeline;
  const Segmentation seg = pipeline.segment(test::stickFigure());
  for (const auto& s : seg.segments)
  {
    ASSERT_GE(s.outline.size(), 3u);
    EXPECT_NEAR(std::abs(cv::contourArea(s.outline)), s.area, 0.01 * s.area);
    EXPECT_FALSE(s.samples.empty());
    EXPECT_TRUE(s.box.contains(s.centroid));
  }
}

TEST(FlowSegmentation, SegmentsAreSortedByAreaAndReducedToK)
{
  SegmentationParams p;
  const auto loop = figureLoop(test::stickFigure());
  for (int k : {1, 2, 4, 6})
  {
    p.num_segments = k;
    const Segmentation seg = segmentCurves({loop}, p);
    EXPECT_EQ(static_cast<int>(seg.segments.size()), k);
    for (size_t i = 1; i < seg.segments.size(); ++i)
      EXPECT_GE(seg.segments[i - 1].area, seg.segments[i].area);
  }
}

TEST(FlowSegmentation, PersistenceRuleFoldsMoreThanBallDistance)
{
  // algorithms.md 1.4: the persistence ratio folds limbs into the torso.
  const auto loop = figureLoop(test::stickFigure());
  SegmentationParams ball, persistence;
  persistence.merge_rule = MergeRule::Persistence;
  ball.num_segments = persistence.num_segments = 100;
  ball.min_area_fraction = persistence.min_area_fraction = 0.0;
  EXPECT_LT(segmentCurves({loop}, persistence).segments.size(), segmentCurves({loop}, ball).segments.size());
}

TEST(FlowSegmentation, HoleIsOutsideByNestingParity)
{
  // An annulus: outer radius 50, inner 20. Inside area = pi (50^2 - 20^2).
  const auto outer = ellipseLoop({100, 100}, 50, 50, 150);
  const auto inner = ellipseLoop({100, 100}, 20, 20, 60);
  const Segmentation seg = segmentCurves({outer, inner}, SegmentationParams());
  const double expected = std::abs(cv::contourArea(outer)) - std::abs(cv::contourArea(inner));
  EXPECT_NEAR(seg.figure_area, expected, 0.01 * expected);
}

TEST(FlowSegmentation, EquivalentRectangleOfARectangleIsTheRectangle)
{
  // A 40 x 20 rectangle sampled every 2 px: sigma_x = 40 / sqrt(12), so centroid +- sqrt(3) sigma = the sides.
  std::vector<cv::Point2f> loop;
  for (int x = 10; x < 50; x += 2)
    loop.emplace_back(static_cast<float>(x), 10.f);
  for (int y = 10; y < 30; y += 2)
    loop.emplace_back(50.f, static_cast<float>(y));
  for (int x = 50; x > 10; x -= 2)
    loop.emplace_back(static_cast<float>(x), 30.f);
  for (int y = 30; y > 10; y -= 2)
    loop.emplace_back(10.f, static_cast<float>(y));
  SegmentationParams p;
  p.num_segments = 1;
  const Segmentation seg = segmentCurves({loop}, p);
  ASSERT_EQ(seg.segments.size(), 1u);
  const cv::Rect2f b = seg.segments[0].core_box;
  EXPECT_NEAR(b.x, 10.0, 0.05);
  EXPECT_NEAR(b.y, 10.0, 0.05);
  EXPECT_NEAR(b.width, 40.0, 0.1);
  EXPECT_NEAR(b.height, 20.0, 0.1);
}

TEST(FlowSegmentation, EquivalentRectangleIgnoresMostOfAThinProtrusion)
{
  // The stick figure's torso segment includes the neck; its bounding box does, the core box mostly not.
  Pipeline pipeline;
  const Segmentation seg = pipeline.segment(test::stickFigure());
  ASSERT_FALSE(seg.segments.empty());
  const Segment& torso = seg.segments[0];
  EXPECT_GT(torso.core_box.y, torso.box.y);
  EXPECT_TRUE((torso.box & torso.core_box) == torso.core_box);
}

namespace
{
// A "U" of two 6-px bars with a 3-px gap: every boundary point has sample points on both sides within less
// than the spacing, so edges along the gap are not Delaunay edges (an empty circle exists on neither side).
cv::Mat slitBlock()
{
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(m, cv::Rect(100, 100, 100, 6), 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(100, 109, 100, 6), 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(194, 100, 6, 15), 255, cv::FILLED);
  return m;
}

PipelineParams rawParams()
{
  PipelineParams p;  // no smoothing or closing, which would fill the slit
  p.preprocess.sigma = 0.0;
  p.preprocess.morph_size = 0;
  p.sampling.smoothing_sigma = 0.0;
  p.sampling.spacing = 12.0;
  p.preprocess.min_figure_area = 10.0;
  return p;
}
}  // namespace

TEST(FlowSegmentation, NonDelaunayBoundaryEdgesAreConstrainedSoAreasStillSumToThePolygon)
{
  Pipeline pipeline(rawParams());
  const Segmentation seg = pipeline.segment(slitBlock());
  ASSERT_GT(seg.missing_delaunay_edges, 0);
  double sum = 0.0;
  for (const auto& s : seg.segments)
    sum += s.area;
  // The slit is outside: constraints keep every triangle inside the polygon.
  const double polygon = std::abs(cv::contourArea(seg.contours[0]));
  EXPECT_NEAR(sum, polygon, 0.01 * polygon);
  EXPECT_LT(sum, 100.0 * 15.0 - 100.0);  // the gap is not filled
}

TEST(FlowSegmentation, DensifyResamplesWhenBoundaryEdgesAreMissing)
{
  PipelineParams p = rawParams();
  Pipeline sparse(p);
  p.sampling.densify = true;
  Pipeline dense(p);
  const Segmentation a = sparse.segment(slitBlock());
  const Segmentation b = dense.segment(slitBlock());
  ASSERT_GT(a.missing_delaunay_edges, 0);
  EXPECT_LT(b.missing_delaunay_edges, a.missing_delaunay_edges);
  EXPECT_GT(b.contours[0].size(), 1.8 * a.contours[0].size());
}

namespace
{
// The stick figure turned about its torso's centre; positive degrees lean its top towards +x.
cv::Mat leaningStickFigure(double degrees)
{
  const cv::Mat upright = test::stickFigure();
  const cv::Mat turn = cv::getRotationMatrix2D(cv::Point2f(160.f, 110.f), -degrees, 1.0);
  cv::Mat out;
  cv::warpAffine(upright, out, turn, upright.size(), cv::INTER_NEAREST);
  return out;
}

double leanDegrees(const Segmentation& seg)
{
  return std::atan2(seg.body_axis.x, -seg.body_axis.y) * 180.0 / CV_PI;
}
}  // namespace

TEST(BodyAxis, FollowsTheTorsoOfAFigureTurnedEitherWay)
{
  Pipeline pipeline;
  for (double degrees : {-40.0, -20.0, 0.0, 30.0})
  {
    const Segmentation seg = pipeline.segment(leaningStickFigure(degrees));
    ASSERT_TRUE(seg.has_figure()) << degrees;
    EXPECT_NEAR(leanDegrees(seg), degrees, 4.0) << degrees;
    EXPECT_LT(seg.body_axis.y, 0.f) << "points up";
    EXPECT_GT(seg.body_elongation, 1.5f) << "the 56x90 torso is elongated";
  }
}

TEST(BodyAxis, ADiscHasNoDirection)
{
  cv::Mat disc = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::circle(disc, {160, 120}, 50, 255, cv::FILLED);
  const Segmentation seg = Pipeline().segment(disc);
  ASSERT_TRUE(seg.has_figure());
  EXPECT_LT(seg.body_elongation, 1.2f);
}
