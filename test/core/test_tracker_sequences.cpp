// The tracker over synthetic sequences: a stick figure's segments and contour built directly (no
// segmentation code), moved, corrupted and interrupted.
#include <torso_tracker/torso_tracking.hpp>

#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace torso_tracker;

namespace
{
// The figure in torso coordinates (torso top-left at the origin), as pixel rectangles:
// torso 40x60, head 20x20 on top, arms 10x50 hanging 8 px away from the torso on 8 px shoulder bars,
// legs 14x60 with an 8 px gap between them.
const cv::Rect kTorso(0, 0, 40, 60), kHead(10, -20, 20, 20);
const cv::Rect kLeftBar(-18, 0, 18, 8), kLeftArm(-18, 0, 10, 50), kRightBar(40, 0, 18, 8), kRightArm(48, 0, 10, 50);
const cv::Rect kLeftLeg(2, 60, 14, 60), kRightLeg(24, 60, 14, 60);

// The union outline, sampled every 3rd boundary pixel (pixel centres), in torso coordinates.
const std::vector<cv::Point2f>& figureOutline()
{
  static const std::vector<cv::Point2f> outline = [] {
    const cv::Point o(100, 60);  // room around the figure in the raster
    cv::Mat mask(260, 320, CV_8UC1, cv::Scalar(0));
    for (const cv::Rect& r : {kTorso, kHead, kLeftBar, kLeftArm, kRightBar, kRightArm, kLeftLeg, kRightLeg})
      cv::rectangle(mask, r + o, cv::Scalar(255), cv::FILLED);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    std::vector<cv::Point2f> out;
    for (size_t i = 0; i < contours.at(0).size(); i += 3)
      out.emplace_back(static_cast<float>(contours[0][i].x - o.x), static_cast<float>(contours[0][i].y - o.y));
    return out;
  }();
  return outline;
}

// Pixel rectangle -> box through its boundary pixel centres (the convention of contour-sample boxes).
cv::Rect2f pixelBox(const cv::Rect& r, cv::Point2f at)
{
  return {r.x + at.x, r.y + at.y, static_cast<float>(r.width - 1), static_cast<float>(r.height - 1)};
}

Segment part(const std::vector<cv::Rect>& rects, cv::Point2f at, const std::vector<cv::Point2f>& outline)
{
  Segment s;
  cv::Rect u = rects[0];
  for (const cv::Rect& r : rects)
    u |= r;
  for (const cv::Rect& r : rects)
    s.area += r.area();
  for (size_t i = 1; i < rects.size(); ++i)
    s.area -= (rects[0] & rects[i]).area();  // the arms' bar and arm overlap
  s.box = pixelBox(u, at);
  s.centroid = cv::Point2f(u.x + 0.5f * u.width, u.y + 0.5f * u.height) + at;
  for (const auto& p : outline)
    if (p.x >= s.box.x && p.x <= s.box.x + s.box.width && p.y >= s.box.y && p.y <= s.box.y + s.box.height)
      s.samples.push_back(p);
  s.outline = {{s.box.x, s.box.y}, {s.box.x + s.box.width, s.box.y}, {s.box.br()}, {s.box.x, s.box.y + s.box.height}};
  return s;
}

enum class Corruption
{
  None,
  Giant,  ///< torso and legs fused into one segment, far larger than the torso
  Split,  ///< the torso cut in two halves
};

// One frame of the figure with its torso's top-left at `at`.
Segmentation figure(cv::Point2f at, Corruption corruption = Corruption::None)
{
  Segmentation seg;
  std::vector<cv::Point2f> outline;
  for (const auto& p : figureOutline())
    outline.push_back(p + at);
  seg.contours = {outline};
  std::vector<Segment> parts;
  if (corruption == Corruption::Giant)
    parts.push_back(part({kTorso, kLeftLeg, kRightLeg}, at, outline));  // 2400 + 2 * 840 = 4080
  else if (corruption == Corruption::Split)
  {
    parts.push_back(part({cv::Rect(0, 0, 40, 30)}, at, outline));  // 1200
    parts.push_back(part({cv::Rect(0, 30, 40, 30)}, at, outline));  // 1200
  }
  else
    parts.push_back(part({kTorso}, at, outline));  // 2400
  if (corruption != Corruption::Giant)
  {
    parts.push_back(part({kLeftLeg}, at, outline));  // 840
    parts.push_back(part({kRightLeg}, at, outline));
  }
  parts.push_back(part({kLeftBar, kLeftArm}, at, outline));  // 144 + 500 - 80 = 564
  parts.push_back(part({kRightBar, kRightArm}, at, outline));
  parts.push_back(part({kHead}, at, outline));  // 400
  std::stable_sort(parts.begin(), parts.end(), [](const Segment& a, const Segment& b) { return a.area > b.area; });
  seg.segments = parts;
  seg.figure_area = 2400 + 400 + 2 * 564 + 2 * 840;
  seg.figure_box = cv::Rect(cvFloor(at.x) - 18, cvFloor(at.y) - 20, 77, 141);
  return seg;
}

cv::Rect2f truthBox(cv::Point2f at) { return pixelBox(kTorso, at); }

// Largest deviation of any box edge from the true torso box.
double boxError(const cv::Rect2f& a, const cv::Rect2f& b)
{
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.br().x - b.br().x), std::abs(a.br().y - b.br().y)});
}

const cv::Point2f kStart(100, 60);

// The thesis's tracker (3.5.3, 4.4.3, 4.6): the tests below that encode its behaviour run with it.
TrackerParams thesis()
{
  TrackerParams p;
  p.method = TrackerMethod::Thesis;
  return p;
}
constexpr double kDt = 1.0 / 30.0;
}  // namespace

TEST(TrackerSequence, FirstFrameInitialisesOnLargestSegment)
{
  TorsoTracker tracker(thesis());
  const Segmentation seg = figure(kStart);
  ASSERT_EQ(seg.segments[0].area, 2400);
  ASSERT_EQ(seg.segments[1].area, 840);
  ASSERT_EQ(seg.segments[3].area, 564);
  const TorsoEstimate e = tracker.update(seg, 0.0);
  EXPECT_TRUE(e.valid);
  EXPECT_EQ(e.source, "init");
  EXPECT_EQ(e.segment_index, 0);
  EXPECT_EQ(e.box, truthBox(kStart));
  EXPECT_FLOAT_EQ(e.confidence, 0.5f);
  EXPECT_FALSE(e.reset);
  ASSERT_EQ(tracker.window().size(), 1u);
  EXPECT_EQ(tracker.window()[0].area, 2400);
  ASSERT_FALSE(e.vertices.empty());
  for (const auto& v : e.vertices)
    EXPECT_TRUE(v.x >= e.box.x && v.x <= e.box.br().x && v.y >= e.box.y && v.y <= e.box.br().y);
}

TEST(TrackerSequence, SteadyFigureConfidenceFollowsEquation36)
{
  TorsoTracker tracker(thesis());
  tracker.update(figure(kStart), 0.0);
  // Frame 2: window areas {2400}, sigma floored at 240, SEM = 240 / 1: ac = 1 - 0.1 = 0.9; perfect match.
  TorsoEstimate e = tracker.update(figure(kStart), kDt);
  EXPECT_EQ(e.source, "largest");
  EXPECT_EQ(e.segment_index, 0);
  EXPECT_NEAR(e.confidence, 0.9, 1e-6);
  EXPECT_EQ(e.match_distance, 0.0);
  // Frame 3: SEM = 240 / sqrt(2): ac = 1 - 0.1 / sqrt(2) = 0.929289.
  e = tracker.update(figure(kStart), 2 * kDt);
  EXPECT_NEAR(e.confidence, 0.929289, 1e-6);
  for (int i = 3; i < 12; ++i)
    e = tracker.update(figure(kStart), i * kDt);
  // Full window of 7 accepted frames: ac = 1 - 0.1 / sqrt(7) = 0.962204.
  EXPECT_NEAR(e.confidence, 0.962204, 1e-6);
  EXPECT_LT(boxError(e.box, truthBox(kStart)), 1e-3);
  EXPECT_EQ(tracker.window().size(), 7u);
  EXPECT_FALSE(e.search_window.empty());
  EXPECT_TRUE(e.search_window.contains(cv::Point(120, 90)));  // the torso centre was inside the search
}

TEST(TrackerSequence, ConstantVelocityLagsAtMostTwoPixelsAfterWindowFills)
{
  for (const cv::Point2f v : {cv::Point2f(2, 0), cv::Point2f(-2, 1), cv::Point2f(1.5f, 2)})
  {
    TorsoTracker tracker(thesis());
    double worst = 0.0;
    for (int i = 0; i < 30; ++i)
    {
      const cv::Point2f at = kStart + v * static_cast<float>(i);
      const TorsoEstimate e = tracker.update(figure(at), i * kDt);
      ASSERT_TRUE(e.valid);
      if (i >= 7)
      {
        worst = std::max(worst, boxError(e.box, truthBox(at)));
        EXPECT_EQ(e.source, "largest") << i;
      }
    }
    EXPECT_LE(worst, 2.0) << "velocity " << v;
  }
}

TEST(TrackerSequence, WeightedMeanAloneLagsThreeFramesBehindSteadyMotion)
{
  // Why matching is needed: without it, equation 3.7 over 7 equally confident frames of a figure moving
  // 2 px/frame reports the mean of offsets 0, -2, ..., -12: 6 px behind.
  TrackerParams p = thesis();
  p.use_matching = false;
  p.drift_correction = false;
  p.regression = false;
  TorsoTracker tracker(p);
  TorsoEstimate e;
  cv::Point2f at;
  for (int i = 0; i < 20; ++i)
  {
    at = kStart + cv::Point2f(2.f * i, 0.f);
    e = tracker.update(figure(at), i * kDt);
  }
  // From frame 13 on, every window frame saw a full window (equal weights).
  EXPECT_NEAR(e.box.x, truthBox(at).x - 6.0, 1e-3);
  EXPECT_NEAR(e.box.width, truthBox(at).width, 1e-3);
}

TEST(TrackerSequence, DriftCorrectionReducesTheLagOfTheWeightedMean)
{
  TrackerParams p = thesis();
  p.use_matching = false;
  p.regression = false;
  TorsoTracker tracker(p);
  TorsoEstimate e;
  cv::Point2f at;
  for (int i = 0; i < 20; ++i)
  {
    at = kStart + cv::Point2f(2.f * i, 0.f);
    e = tracker.update(figure(at), i * kDt);
  }
  // The weighted mean lags 6 px (previous test). Its left side is then 6 px outside the torso's side
  // (the vertical contour in the box's left half), its right side inside the torso with no vertical
  // contour in the right half: shift 6 / 2 = 3, lag 3 (the thesis' "eliminated most of the drift").
  const double lag = truthBox(at).x - e.box.x;
  EXPECT_NEAR(lag, 3.0, 1e-3);
  EXPECT_NEAR(e.box.y, truthBox(at).y, 1e-3);
}

TEST(TrackerSequence, SplitTorsoIsRecoveredByCombiningTheTwoLargest)
{
  TorsoTracker tracker(thesis());
  const cv::Point2f v(1, 0);
  for (int i = 0; i < 12; ++i)
    tracker.update(figure(kStart + v * static_cast<float>(i)), i * kDt);
  const cv::Point2f at = kStart + v * 12.f;
  const TorsoEstimate e = tracker.update(figure(at, Corruption::Split), 12 * kDt);
  // Half the torso (1200) is far outside 2400 +- 240; the two halves together are exactly 2400.
  EXPECT_EQ(e.source, "combined");
  EXPECT_EQ(e.segment_index, -1);
  // Half of 1 - 0.1 / sqrt(7), times a perfect match.
  EXPECT_NEAR(e.confidence, 0.5 * 0.962204, 1e-5);
  EXPECT_LE(boxError(e.box, truthBox(at)), 2.0);
  const WindowEntry& w = tracker.window().back();
  EXPECT_EQ(w.area, 2400);
  EXPECT_NEAR(w.confidence, 0.5 * 0.962204, 1e-5);
  EXPECT_EQ(w.box, truthBox(at));  // the union of the halves' boxes
  // And the next, clean frame is measured normally again.
  const TorsoEstimate next = tracker.update(figure(kStart + v * 13.f), 13 * kDt);
  EXPECT_EQ(next.source, "largest");
  EXPECT_LE(boxError(next.box, truthBox(kStart + v * 13.f)), 2.0);
}

TEST(TrackerSequence, GiantSpuriousSegmentDoesNotMoveTheTorso)
{
  TorsoTracker tracker(thesis());
  const cv::Point2f v(1, 0.5f);
  TorsoEstimate before;
  for (int i = 0; i < 12; ++i)
    before = tracker.update(figure(kStart + v * static_cast<float>(i)), i * kDt);
  const cv::Point2f at = kStart + v * 12.f;
  const TorsoEstimate e = tracker.update(figure(at, Corruption::Giant), 12 * kDt);
  // 4080 fails, 4080 + 564 fails: the frame's own box is not used; the model is placed by matching.
  EXPECT_EQ(e.source, "matched");
  EXPECT_EQ(e.segment_index, -1);
  EXPECT_LE(boxError(e.box, truthBox(at)), 2.0);
  EXPECT_LT(e.confidence, 0.3f);
  EXPECT_EQ(tracker.window().back().confidence, 0.0);
  const TorsoEstimate next = tracker.update(figure(kStart + v * 13.f), 13 * kDt);
  EXPECT_EQ(next.source, "largest");
  EXPECT_LE(boxError(next.box, truthBox(kStart + v * 13.f)), 2.0);
}

TEST(TrackerSequence, GiantSegmentWithoutMatchingIsHeld)
{
  TrackerParams p = thesis();
  p.use_matching = false;
  TorsoTracker tracker(p);
  for (int i = 0; i < 10; ++i)
    tracker.update(figure(kStart), i * kDt);
  const TorsoEstimate e = tracker.update(figure(kStart, Corruption::Giant), 10 * kDt);
  EXPECT_EQ(e.source, "held");
  EXPECT_FLOAT_EQ(e.confidence, 0.1f);
  EXPECT_LE(boxError(e.box, truthBox(kStart)), 1.0);  // the giant box (120 px tall) did not leak in
  EXPECT_EQ(e.match_distance, -1.0);
  EXPECT_TRUE(e.search_window.empty());
}

TEST(TrackerSequence, ConfidenceFallsWhenCombinedSynthesisedOrMatchedBadly)
{
  auto steady = [](TorsoTracker& t) {
    for (int i = 0; i < 10; ++i)
      t.update(figure(kStart), i * kDt);
  };
  TorsoTracker a(thesis()), b(thesis()), c(thesis()), d(thesis());
  steady(a);
  steady(b);
  steady(c);
  steady(d);
  const float measured = a.update(figure(kStart), 10 * kDt).confidence;
  const float combined = b.update(figure(kStart, Corruption::Split), 10 * kDt).confidence;
  const float matched = c.update(figure(kStart, Corruption::Giant), 10 * kDt).confidence;
  // Segments where they were, but the contour 25 px further right (beyond the 12 px search): the area
  // passes, the best match is bad, the confidence drops below half.
  Segmentation moved = figure(kStart);
  for (auto& p : moved.contours[0])
    p.x += 25.f;
  const TorsoEstimate bad = d.update(moved, 10 * kDt);
  EXPECT_EQ(bad.source, "largest");
  EXPECT_EQ(bad.match_distance, -1.0);
  EXPECT_GT(measured, combined);
  EXPECT_GT(combined, matched);
  EXPECT_LT(bad.confidence, 0.5f * measured);
  EXPECT_GT(bad.confidence, 0.f);
  EXPECT_GT(matched, 0.f);
}

TEST(TrackerSequence, BackwardsTimeResetsAndReinitialises)
{
  TorsoTracker tracker(thesis());
  for (int i = 0; i < 5; ++i)
    tracker.update(figure(kStart), 1.0 + i * kDt);
  // A repeated stamp is not a jump backwards.
  EXPECT_FALSE(tracker.update(figure(kStart), 1.0 + 4 * kDt).reset);
  const cv::Point2f elsewhere(40, 50);
  const TorsoEstimate e = tracker.update(figure(elsewhere), 0.5);
  EXPECT_TRUE(e.reset);
  EXPECT_EQ(e.source, "init");
  EXPECT_EQ(e.box, truthBox(elsewhere));
  EXPECT_EQ(tracker.window().size(), 1u);
  const TorsoEstimate after = tracker.update(figure(elsewhere), 0.5 + kDt);
  EXPECT_FALSE(after.reset);
  EXPECT_EQ(after.source, "largest");
}

TEST(TrackerSequence, EmptyRunThenFigureReinitialisesCleanly)
{
  TrackerParams p = thesis();
  p.max_missed_frames = 5;
  TorsoTracker tracker(p);
  int frame = 0;
  for (; frame < 10; ++frame)
    tracker.update(figure(kStart), frame * kDt);
  ASSERT_EQ(tracker.window().size(), 7u);
  for (int k = 1; k <= 5; ++k, ++frame)
  {
    const TorsoEstimate e = tracker.update(Segmentation(), frame * kDt);
    EXPECT_FALSE(e.valid);
    EXPECT_EQ(e.confidence, 0.f);
    EXPECT_EQ(e.source, "none");
    EXPECT_TRUE(e.vertices.empty());
    EXPECT_EQ(e.reset, k == 5) << k;
    EXPECT_EQ(tracker.window().size(), k < 5 ? 7u : 0u) << k;  // kept, until the 5th empty frame
  }
  const cv::Point2f elsewhere(180, 90);
  const TorsoEstimate e = tracker.update(figure(elsewhere), frame * kDt);
  EXPECT_EQ(e.source, "init");
  EXPECT_EQ(e.box, truthBox(elsewhere));
  EXPECT_EQ(tracker.window().size(), 1u);
  // The following frames track from the new place, with no memory of the old one.
  const TorsoEstimate next = tracker.update(figure(elsewhere), (frame + 1) * kDt);
  EXPECT_EQ(next.source, "largest");
  EXPECT_LT(boxError(next.box, truthBox(elsewhere)), 1e-3);
}

TEST(TrackerSequence, ShortGapKeepsTheWindow)
{
  TorsoTracker tracker(thesis());  // max_missed_frames = 10
  for (int i = 0; i < 4; ++i)
    tracker.update(figure(kStart), i * kDt);
  for (int i = 4; i < 7; ++i)
    EXPECT_FALSE(tracker.update(Segmentation(), i * kDt).reset);
  EXPECT_EQ(tracker.window().size(), 4u);
  const TorsoEstimate e = tracker.update(figure(kStart), 7 * kDt);
  EXPECT_EQ(e.source, "largest");
  EXPECT_EQ(tracker.window().size(), 5u);
  EXPECT_LT(boxError(e.box, truthBox(kStart)), 1e-3);
}

TEST(TrackerSequence, WindowSizeChangeResetsOtherChangesDoNot)
{
  TorsoTracker tracker(thesis());
  for (int i = 0; i < 5; ++i)
    tracker.update(figure(kStart), i * kDt);
  TrackerParams p = tracker.params();
  p.tolerance = 2.0;
  tracker.setParams(p);
  EXPECT_EQ(tracker.window().size(), 5u);
  p.window_size = 9;
  tracker.setParams(p);
  EXPECT_TRUE(tracker.window().empty());
  EXPECT_EQ(tracker.update(figure(kStart), 5 * kDt).source, "init");
}

TEST(TrackerSequence, WindowOfRejectedFramesStartsAgainOnTheLargest)
{
  // A lasting change the window never accepts (here: the fused segment stays) must not freeze the
  // tracker: once no accepted frame is left in the window, it re-initialises on the current largest.
  TrackerParams p = thesis();
  p.window_size = 4;
  TorsoTracker tracker(p);
  for (int i = 0; i < 6; ++i)
    tracker.update(figure(kStart), i * kDt);
  TorsoEstimate e;
  for (int i = 6; i < 9; ++i)
  {
    e = tracker.update(figure(kStart, Corruption::Giant), i * kDt);
    EXPECT_EQ(e.source, "matched") << i;
  }
  e = tracker.update(figure(kStart, Corruption::Giant), 9 * kDt);  // 4th rejected frame in a window of 4
  EXPECT_EQ(e.source, "init");
  EXPECT_TRUE(e.reset);
  EXPECT_FLOAT_EQ(e.box.height, 119.f);
}

TEST(TrackerSequence, WithoutContoursFallsBackOnSegmentOutlines)
{
  // A segmentation that leaves `contours` empty: the segments' outlines (here their box corners) carry
  // the vertices and the distance map, and a 2 px/frame motion is still followed.
  TorsoTracker tracker(thesis());
  TorsoEstimate e;
  cv::Point2f at;
  for (int i = 0; i < 15; ++i)
  {
    at = kStart + cv::Point2f(2.f * i, 0.f);
    Segmentation s = figure(at);
    s.contours.clear();
    e = tracker.update(s, i * kDt);
    ASSERT_TRUE(e.valid);
  }
  EXPECT_EQ(e.source, "largest");
  EXPECT_FALSE(e.vertices.empty());
  EXPECT_GE(e.match_distance, 0.0);
  EXPECT_LE(boxError(e.box, truthBox(at)), 2.0);
}

TEST(TrackerSequence, NonFiniteStampIsRefusedWithoutTouchingTheState)
{
  TorsoTracker tracker(thesis());
  for (int i = 0; i < 3; ++i)
    tracker.update(figure(kStart), i * kDt);
  const TorsoEstimate e = tracker.update(figure(kStart), std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.source, "none");
  EXPECT_EQ(tracker.window().size(), 3u);
  EXPECT_EQ(tracker.update(figure(kStart), 3 * kDt).source, "largest");
}

// ---- TrackerMethod::Improved: the body-proportion box of the current frame ------------------------------

namespace
{
// The figure with maximal balls: the torso's (radius 20, the thickest part) and thinner ones elsewhere.
Segmentation figureWithBalls(cv::Point2f at, Corruption corruption = Corruption::None)
{
  Segmentation seg = figure(at, corruption);
  for (Segment& s : seg.segments)
  {
    s.ball_center = s.centroid;
    s.ball_radius = 0.5f * std::min(s.box.width, s.box.height);
  }
  return seg;
}

// The figure spans y = at.y - 20 (head top) to at.y + 119 (feet): H = 139.
cv::Rect2f proportionTruth(cv::Point2f at, const TrackerParams& p)
{
  const float top = at.y - 20.f, h = 139.f;
  const float w = std::min(39.f, static_cast<float>(2.0 * p.torso_half_width * 19.5));
  return {at.x + 19.5f - 0.5f * w, top + static_cast<float>(p.torso_top) * h, w,
          static_cast<float>(p.torso_bottom - p.torso_top) * h};
}
}  // namespace

TEST(TrackerImproved, IsTheDefaultMethod)
{
  EXPECT_EQ(TrackerParams().method, TrackerMethod::Improved);
}

TEST(TrackerImproved, ReportsTheCurrentFramesProportionBoxWithoutLag)
{
  // The thesis's window mean lags a moving figure until matching catches up; the improved box is cut from
  // the current frame, so it is exact from the first frame on, at any speed.
  const TrackerParams p;
  TorsoTracker tracker(p);
  const cv::Point2f v(4, 1);
  for (int i = 0; i < 20; ++i)
  {
    const cv::Point2f at = kStart + v * static_cast<float>(i);
    const TorsoEstimate e = tracker.update(figureWithBalls(at), i * kDt);
    ASSERT_TRUE(e.valid);
    EXPECT_LE(boxError(e.box, proportionTruth(at, p)), 0.51) << i;
    EXPECT_EQ(e.segment_index, 0) << i;  // the torso segment (largest here) has the largest ball
  }
}

TEST(TrackerImproved, GiantFusedSegmentKeepsTheTorsoWidthAndHeight)
{
  // Torso and legs fused: the thesis's union box would be 120 px tall; the proportion box reads the height
  // from the figure and caps the width at the ball, so the frame's box does not bloat.
  const TrackerParams p;
  TorsoTracker tracker(p);
  for (int i = 0; i < 10; ++i)
    tracker.update(figureWithBalls(kStart), i * kDt);
  const TorsoEstimate e = tracker.update(figureWithBalls(kStart, Corruption::Giant), 10 * kDt);
  ASSERT_TRUE(e.valid);
  EXPECT_LE(boxError(e.box, proportionTruth(kStart, p)), 0.51);
}

TEST(TrackerImproved, WithoutBallsFallsBackOnTheThesisBox)
{
  TorsoTracker improved, thesis_tracker(thesis());
  for (int i = 0; i < 12; ++i)
  {
    const cv::Point2f at = kStart + cv::Point2f(2, 0) * static_cast<float>(i);
    const TorsoEstimate a = improved.update(figure(at), i * kDt), b = thesis_tracker.update(figure(at), i * kDt);
    EXPECT_EQ(a.box, b.box) << i;
    EXPECT_EQ(a.confidence, b.confidence) << i;
  }
}

TEST(TrackerImproved, ThesisMethodDiffersFromImprovedOnTheSameFrames)
{
  // The flag selects the reported box: on a figure with balls the two variants answer differently.
  TorsoTracker improved, thesis_tracker(thesis());
  const TorsoEstimate a = improved.update(figureWithBalls(kStart), 0.0);
  const TorsoEstimate b = thesis_tracker.update(figureWithBalls(kStart), 0.0);
  EXPECT_GT(boxError(a.box, b.box), 5.0);
  EXPECT_LE(boxError(b.box, truthBox(kStart)), 0.01);  // the thesis: the largest segment's box
}
