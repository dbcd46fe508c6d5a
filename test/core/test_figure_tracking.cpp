// Several people (thesis 6.3.1): figures from connected components, the gating rule, merges, and track
// identities over crossing, occlusion, disappearance and noise.
#include <torso_tracker/figure_tracking.hpp>
#include <torso_tracker/pipeline.hpp>
#include <torso_tracker/preprocessing.hpp>

#include "shapes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace torso_tracker;

namespace
{
constexpr double kDt = 1.0 / 30.0;

// Two stick figures (each ~124 px wide) on a 640x240 canvas; they overlap into one blob when closer than that.
cv::Mat twoFigures(int x_a, int x_b)
{
  cv::Mat m = test::stickFigure(x_a, 110, cv::Size(640, 240));
  cv::bitwise_or(m, test::stickFigure(x_b, 110, cv::Size(640, 240)), m);
  return m;
}

const FigureResult* byId(const FrameResult& r, int id)
{
  for (const FigureResult& f : r.figures)
    if (f.track_id == id)
      return &f;
  return nullptr;
}

float centreX(const cv::Rect2f& box)
{
  return box.x + box.width / 2.f;
}

TrackPrediction track(float x, float y, double area, float height)
{
  TrackPrediction t;
  t.centroid = cv::Point2f(x, y);
  t.area = area;
  t.box = cv::Rect2f(x - height / 4.f, y - height / 2.f, height / 2.f, height);
  return t;
}

FigureObservation figure(float x, float y, double area, cv::Rect2f box = cv::Rect2f())
{
  FigureObservation f;
  f.centroid = cv::Point2f(x, y);
  f.area = area;
  f.box = box;
  return f;
}
}  // namespace

TEST(FigureSeparation, EachConnectedComponentIsAFigureLargestFirst)
{
  cv::Mat m = twoFigures(150, 480);
  cv::ellipse(m, cv::Point(480, 110), cv::Size(36, 55), 0, 0, 360, 255, cv::FILLED);  // B's torso bigger
  const auto figures = preprocessFigures(m, PreprocessParams(), 4, 0.25, {}, 0.0);
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_GT(figures[0].figure_box.x, 320);  // B, the larger one, first
  EXPECT_LT(figures[1].figure_box.x, 320);
  EXPECT_GT(cv::contourArea(figures[0].outer_contour), cv::contourArea(figures[1].outer_contour));
}

TEST(FigureSeparation, ComponentsBelowTheFractionOfTheLargestAreNotFigures)
{
  cv::Mat m = test::stickFigure(160, 110, cv::Size(640, 240));
  cv::circle(m, {500, 120}, 20, 255, cv::FILLED);  // ~1260 px^2 against a figure of ~8000 px^2
  EXPECT_EQ(preprocessFigures(m, PreprocessParams(), 4, 0.25, {}, 0.0).size(), 1u);
  EXPECT_EQ(preprocessFigures(m, PreprocessParams(), 4, 0.1, {}, 0.0).size(), 2u);
  EXPECT_EQ(preprocessFigures(m, PreprocessParams(), 1, 0.0, {}, 0.0).size(), 1u);  // max_figures caps the count
}

// vtest.avi: walkers 65-75 px tall seen from the side cover 450-700 px (0.002 of the image dropped them).
TEST(FigureSeparation, ASidewaysWalkerSixtyPixelsTallIsAFigureAtTheDefaultSize)
{
  cv::Mat m = cv::Mat::zeros(576, 768, CV_8UC1);
  cv::rectangle(m, cv::Rect(300, 200, 11, 62), 255, cv::FILLED);  // ~600 px, 0.14 % of the image
  cv::rectangle(m, cv::Rect(600, 300, 8, 8), 255, cv::FILLED);    // speckle
  const FigureTrackingParams fp;
  const auto figures =
      preprocessFigures(m, PreprocessParams(), fp.max_figures, fp.min_figure_fraction, {}, 0.0, fp.min_image_fraction);
  ASSERT_EQ(figures.size(), 1u);
  EXPECT_NEAR(figures[0].figure_box.x, 300, 3);  // the walker, not the speckle
}

TEST(FigureSeparation, PreprocessIsTheLargestFigure)
{
  const cv::Mat m = twoFigures(150, 480);
  const PreprocessResult one = preprocess(m, PreprocessParams());
  const auto all = preprocessFigures(m, PreprocessParams(), 4, 0.25, {}, 0.0);
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(one.figure_box, all.front().figure_box);
}

TEST(FigureAssociation, CostIsDistanceInHeightsPlusLogAreaRatio)
{
  FigureTrackingParams p;  // gate 0.5 heights, area factor 3
  const TrackPrediction t = track(100, 100, 1000, 100);
  // 50 px away = 0.5 heights, same area: 0.5 exactly, on the gate.
  EXPECT_NEAR(associationCost(t, figure(130, 140, 1000), p), 0.5, 1e-9);
  // 30 px away, twice the area: 0.3 + ln 2.
  EXPECT_NEAR(associationCost(t, figure(100, 130, 2000), p), 0.3 + std::log(2.0), 1e-9);
  EXPECT_NEAR(associationCost(t, figure(100, 130, 500), p), 0.3 + std::log(2.0), 1e-9);  // either way
  EXPECT_LT(associationCost(t, figure(160, 100, 1000), p), 0.0);  // 0.6 heights: outside
  EXPECT_LT(associationCost(t, figure(100, 100, 3100), p), 0.0);  // area factor 3.1: outside
  EXPECT_LT(associationCost(t, figure(100, 100, 0), p), 0.0);
}

TEST(FigureAssociation, CheapestPairsWinOneToOne)
{
  FigureTrackingParams p;
  const std::vector<TrackPrediction> tracks{track(100, 100, 1000, 100), track(140, 100, 1000, 100)};
  // Figure 0 is near track 1, figure 1 near track 0; both are inside both gates.
  const std::vector<FigureObservation> figures{figure(138, 100, 1000), figure(104, 100, 1000)};
  const Association a = associate(tracks, figures, p);
  EXPECT_EQ(a.figure_of_track, (std::vector<int>{1, 0}));
  EXPECT_EQ(a.track_of_figure, (std::vector<int>{1, 0}));
  EXPECT_EQ(a.merge_of_track, (std::vector<int>{-1, -1}));
}

TEST(FigureAssociation, BlobOverTwoPredictionsAndLargerThanEitherIsAMerge)
{
  FigureTrackingParams p;  // merge_area_ratio 1.4
  const std::vector<TrackPrediction> tracks{track(100, 100, 1000, 100), track(160, 100, 1000, 100)};
  const cv::Rect2f blob_box(60, 40, 140, 120);
  Association a = associate(tracks, {figure(130, 100, 1700, blob_box)}, p);
  EXPECT_EQ(a.merge_of_track, (std::vector<int>{0, 0}));
  EXPECT_EQ(a.figure_of_track, (std::vector<int>{-1, -1}));  // neither is updated from the blob
  EXPECT_EQ(a.track_of_figure, (std::vector<int>{Association::kMerged}));  // and it starts no track
  // Not larger than one person: one of them simply continues, the other is unseen.
  a = associate(tracks, {figure(105, 100, 1100, blob_box)}, p);
  EXPECT_EQ(a.figure_of_track, (std::vector<int>{0, -1}));
  // ... unless the two were already merged: full overlap keeps the merge.
  std::vector<TrackPrediction> merged = tracks;
  merged[0].merged = merged[1].merged = true;
  merged[0].merge_box = merged[1].merge_box = blob_box;
  a = associate(merged, {figure(130, 100, 1000, blob_box)}, p);
  EXPECT_EQ(a.merge_of_track, (std::vector<int>{0, 0}));
  // A merge ends when one of its tracks has a figure of its own within the gate again.
  a = associate(merged, {figure(100, 100, 1000, blob_box), figure(175, 100, 1000, cv::Rect2f(140, 40, 70, 120))}, p);
  EXPECT_EQ(a.figure_of_track, (std::vector<int>{0, 1}));
}

// A foot or leg the background cut off becomes a short track of its own; when it joins the person again, the
// person's track continues from the blob instead of both being held as a merge (generated camera scene seed 1002).
TEST(FigureAssociation, AFragmentTrackInsideAPersonsBlobMakesNoMerge)
{
  FigureTrackingParams p;
  const std::vector<TrackPrediction> tracks{track(100, 100, 1000, 100), track(110, 140, 150, 30)};
  const cv::Rect2f blob_box(70, 50, 60, 110);  // holds both predictions, 1.4x the person's area
  const Association a = associate(tracks, {figure(102, 102, 1400, blob_box)}, p);
  EXPECT_EQ(a.merge_of_track, (std::vector<int>{-1, -1}));
  EXPECT_EQ(a.figure_of_track, (std::vector<int>{0, -1}));  // the person continues; the fragment is unseen
  // Two people of the blob's height in the same blob are still a merge.
  const std::vector<TrackPrediction> people{track(90, 100, 1000, 100), track(115, 100, 1000, 100)};
  EXPECT_EQ(associate(people, {figure(102, 102, 1400, blob_box)}, p).merge_of_track, (std::vector<int>{0, 0}));
}

TEST(FigureAssociation, OutOfAMergeSizeAndFeetDecideNotPosition)
{
  FigureTrackingParams p;
  TrackPrediction tall = track(100, 100, 1000, 100), small = track(160, 100, 700, 80);  // feet at 150 and 140
  const cv::Rect2f blob_box(60, 40, 140, 120);
  tall.merged = small.merged = true;
  tall.merge_box = small.merge_box = blob_box;
  // They turned back: the tall one is now right of where the small one was predicted, and the other way round.
  const FigureObservation tall_figure = figure(165, 100, 1000, cv::Rect2f(140, 50, 50, 100));
  const FigureObservation small_figure = figure(95, 100, 700, cv::Rect2f(75, 60, 40, 80));
  // Same height and feet, 65 px = 0.65 heights from the prediction: 0.25 * 0.65.
  EXPECT_NEAR(associationCost(tall, tall_figure, p), 0.25 * 0.65, 1e-6);
  const Association a = associate({tall, small}, {tall_figure, small_figure}, p);
  EXPECT_EQ(a.figure_of_track, (std::vector<int>{0, 1}));
  // Outside the merge's box nothing continues it.
  EXPECT_LT(associationCost(tall, figure(300, 100, 1000, cv::Rect2f(275, 50, 50, 100)), p), 0.0);
}

TEST(FigureTracking, TwoPeopleCrossingKeepTheirIdsThroughTheMerge)
{
  Pipeline pipeline;
  const int frames = 60;
  bool merged_seen = false;
  std::set<int> ids;
  int id_a = 0, id_b = 0;  // A starts left, B right
  FrameResult r;
  for (int i = 0; i < frames; ++i)
  {
    const int x_a = 100 + 440 * i / (frames - 1), x_b = 540 - 440 * i / (frames - 1);
    r = pipeline.process(twoFigures(x_a, x_b), i * kDt);
    ASSERT_TRUE(r.ok) << r.error;
    if (i == 0)
    {
      ASSERT_EQ(r.figures.size(), 2u);
      const bool first_left = centreX(r.figures[0].figure_box) < 320.f;
      id_a = r.figures[first_left ? 0 : 1].track_id;
      id_b = r.figures[first_left ? 1 : 0].track_id;
    }
    for (const FigureResult& f : r.figures)
    {
      ids.insert(f.track_id);
      merged_seen = merged_seen || f.state == TrackState::Occluded;
      if (f.state == TrackState::Occluded)
        EXPECT_EQ(r.merged.size(), 1u) << "the blob of the merge is kept, segmented, for the debug image";
    }
    if (std::abs(x_a - x_b) > 160 && i >= 3)  // apart: both tracked, each where it should be
    {
      const FigureResult* a = byId(r, id_a);
      const FigureResult* b = byId(r, id_b);
      ASSERT_TRUE(a && b) << "frame " << i;
      EXPECT_EQ(a->state, TrackState::Tracked) << "frame " << i;
      EXPECT_EQ(b->state, TrackState::Tracked) << "frame " << i;
      EXPECT_NEAR(centreX(a->torso.box), x_a, 12.f) << "frame " << i;
      EXPECT_NEAR(centreX(b->torso.box), x_b, 12.f) << "frame " << i;
    }
  }
  EXPECT_TRUE(merged_seen);
  EXPECT_EQ(ids, (std::set<int>{1, 2}));  // no third track was started from the blob
  ASSERT_NE(byId(r, id_a), nullptr);
  EXPECT_GT(centreX(byId(r, id_a)->torso.box), 500.f);  // the one that started left ends right
}

TEST(FigureTracking, TrackIsHeldThroughAShortGapAndDroppedAfterHoldFrames)
{
  PipelineParams params;
  params.figures.hold_frames = 5;
  Pipeline pipeline(params);
  const cv::Mat empty = cv::Mat::zeros(240, 640, CV_8UC1);
  int i = 0;
  for (; i < 10; ++i)
    pipeline.process(test::stickFigure(100 + 6 * i, 110, cv::Size(640, 240)), i * kDt);
  // Five empty frames: held, predicted along its motion, confidence decaying, not primary.
  float last_confidence = 1.f;
  for (int k = 0; k < 5; ++k, ++i)
  {
    const FrameResult r = pipeline.process(empty, i * kDt);
    ASSERT_EQ(r.figures.size(), 1u);
    EXPECT_EQ(r.figures[0].state, TrackState::Held);
    EXPECT_EQ(r.primary, -1);
    EXPECT_FALSE(r.torso.valid);  // `torso` reports what is seen
    EXPECT_NEAR(centreX(r.figures[0].torso.box), 100 + 6 * i, 8.f);
    EXPECT_LT(r.figures[0].torso.confidence, last_confidence);
    last_confidence = r.figures[0].torso.confidence;
  }
  FrameResult r = pipeline.process(test::stickFigure(100 + 6 * i, 110, cv::Size(640, 240)), i * kDt);
  ++i;
  ASSERT_EQ(r.figures.size(), 1u);
  EXPECT_EQ(r.figures[0].track_id, 1);  // found again where it was predicted
  EXPECT_EQ(r.figures[0].state, TrackState::Tracked);
  EXPECT_EQ(r.primary, 0);
  for (int k = 0; k < 6; ++k, ++i)
    r = pipeline.process(empty, i * kDt);
  EXPECT_TRUE(r.figures.empty());  // six unseen frames > hold_frames
  r = pipeline.process(test::stickFigure(200, 110, cv::Size(640, 240)), i * kDt);
  ASSERT_EQ(r.figures.size(), 1u);
  EXPECT_EQ(r.figures[0].track_id, 2);  // ids are not reused
}

TEST(FigureTracking, PrimaryIsTheOldestConfirmedTrackNotTheLargest)
{
  Pipeline pipeline;
  int i = 0;
  for (; i < 5; ++i)
    pipeline.process(test::stickFigure(150, 110, cv::Size(640, 240)), i * kDt);
  cv::Mat frame = twoFigures(150, 480);
  cv::ellipse(frame, cv::Point(480, 110), cv::Size(40, 60), 0, 0, 360, 255, cv::FILLED);  // the newcomer is larger
  FrameResult r;
  for (; i < 12; ++i)
    r = pipeline.process(frame, i * kDt);
  ASSERT_EQ(r.figures.size(), 2u);
  ASSERT_GE(r.primary, 0);
  EXPECT_EQ(r.figures[static_cast<size_t>(r.primary)].track_id, 1);
  EXPECT_LT(centreX(r.torso.box), 320.f);
}

TEST(FigureTracking, ABlobSeenOnceIsNeitherConfirmedNorKept)
{
  Pipeline pipeline;
  int i = 0;
  for (; i < 5; ++i)
    pipeline.process(test::stickFigure(150, 110, cv::Size(640, 240)), i * kDt);
  cv::Mat m = test::stickFigure(150, 110, cv::Size(640, 240));
  cv::ellipse(m, cv::Point(500, 120), cv::Size(30, 50), 0, 0, 360, 255, cv::FILLED);
  FrameResult r = pipeline.process(m, i++ * kDt);
  ASSERT_EQ(r.figures.size(), 2u);
  EXPECT_TRUE(r.figures[0].confirmed);
  EXPECT_FALSE(r.figures[1].confirmed);
  r = pipeline.process(test::stickFigure(150, 110, cv::Size(640, 240)), i++ * kDt);
  EXPECT_EQ(r.figures.size(), 1u);  // an unconfirmed track is dropped at its first miss
}

TEST(FigureTracking, WithPublishUnconfirmedANewTrackIsPublishedFromItsFirstFrame)
{
  for (bool early : {false, true})
  {
    PipelineParams params;
    params.figures.publish_unconfirmed = early;
    Pipeline pipeline(params);
    int i = 0;
    for (; i < 5; ++i)
      pipeline.process(test::stickFigure(150, 110, cv::Size(640, 240)), i * kDt);
    FrameResult r;
    for (int seen = 1; seen <= 3; ++seen, ++i)
    {
      r = pipeline.process(twoFigures(150, 480), i * kDt);
      ASSERT_EQ(r.figures.size(), 2u);
      const FigureResult& newcomer = r.figures[1];
      EXPECT_EQ(newcomer.confirmed, seen == 3);
      EXPECT_EQ(newcomer.published, early || seen == 3) << "frame " << seen << " of the newcomer";
      EXPECT_TRUE(r.figures[0].published);
    }
  }
}

TEST(FigureTracking, StampGoingBackwardsDropsEveryTrack)
{
  Pipeline pipeline;
  for (int i = 0; i < 5; ++i)
    pipeline.process(twoFigures(150, 480), 10.0 + i * kDt);
  const FrameResult r = pipeline.process(twoFigures(150, 480), 1.0);
  EXPECT_TRUE(r.torso.reset);
  ASSERT_EQ(r.figures.size(), 2u);
  EXPECT_EQ(r.figures[0].track_id, 3);  // new tracks, new ids
  EXPECT_EQ(r.figures[0].age, 1);
}

TEST(FigureTracking, OneFigureAllowedTracksOnlyTheLargest)
{
  PipelineParams params;
  params.figures.max_figures = 1;
  Pipeline pipeline(params);
  cv::Mat m = twoFigures(150, 480);
  cv::ellipse(m, cv::Point(480, 110), cv::Size(36, 55), 0, 0, 360, 255, cv::FILLED);
  const FrameResult r = pipeline.process(m, 0.0);
  ASSERT_EQ(r.figures.size(), 1u);
  EXPECT_GT(centreX(r.torso.box), 320.f);
}

TEST(FigureTracking, AFrameOfManyEqualBlobsIsCappedAtMaxFigures)
{
  cv::Mat m = cv::Mat::zeros(240, 640, CV_8UC1);
  for (int k = 0; k < 20; ++k)
    cv::circle(m, cv::Point(20 + 32 * k, 120), 12, 255, cv::FILLED);
  Pipeline pipeline;
  FrameResult r;
  for (int i = 0; i < 5; ++i)
  {
    r = pipeline.process(m, i * kDt);
    ASSERT_TRUE(r.ok) << r.error;
  }
  // max_figures (12 by default, for a crowd): the rest is not segmented at all
  EXPECT_EQ(r.figures.size(), static_cast<size_t>(PipelineParams().figures.max_figures));
  EXPECT_LT(PipelineParams().figures.max_figures, 20);
  for (const FigureResult& f : r.figures)
    EXPECT_EQ(f.state, TrackState::Tracked);
}

namespace
{
// Two stick figures walking towards each other until `touch_from`, then standing with their hands joined by a
// 6 px bar: one component.
cv::Mat holdingHands(int i, int touch_from)
{
  cv::Mat m = twoFigures(245 + std::min(i, touch_from), 395 - std::min(i, touch_from));
  if (i >= touch_from)
    cv::rectangle(m, cv::Rect(300, 117, 40, 6), 255, cv::FILLED);  // hands at y ~120 meet in the middle
  return m;
}
}  // namespace

TEST(FigureSeparation, AThinBridgeBetweenTwoExpectedPeopleIsCut)
{
  cv::Mat m = holdingHands(10, 10);
  ASSERT_EQ(preprocessFigures(m, PreprocessParams(), 4, 0.25, {}, 0.2).size(), 1u);  // one component
  const std::vector<cv::Point2f> people{{255.f, 120.f}, {385.f, 120.f}};
  const auto cut = preprocessFigures(m, PreprocessParams(), 4, 0.25, people, 0.2);
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_EQ((cut[0].figure_box & cut[1].figure_box).area(), 0);  // cut at one column: side by side
  // Bodies that overlap (every column between them over the limit) stay one blob: a merge, not a bridge.
  cv::rectangle(m, cv::Rect(250, 40, 140, 160), 255, cv::FILLED);
  EXPECT_EQ(preprocessFigures(m, PreprocessParams(), 4, 0.25, people, 0.2).size(), 1u);
}

TEST(FigureTracking, PeopleHoldingHandsStayTrackedNotMerged)
{
  for (const double bridge : {0.2, 0.0})
  {
    PipelineParams params;
    params.figures.max_bridge = bridge;
    Pipeline pipeline(params);
    FrameResult r;
    for (int i = 0; i < 30; ++i)
      r = pipeline.process(holdingHands(i, 10), i * kDt);
    ASSERT_EQ(r.figures.size(), 2u) << "bridge " << bridge;
    for (const FigureResult& f : r.figures)
      EXPECT_EQ(f.state, bridge > 0.0 ? TrackState::Tracked : TrackState::Occluded) << "bridge " << bridge;
  }
}

namespace torso_tracker
{
namespace
{
// A far person (60 px tall) beside a near one (240 px): 1/16 of its area, a figure all the same.
cv::Mat nearAndFarPerson()
{
  cv::Mat m = cv::Mat::zeros(576, 768, CV_8UC1);
  cv::ellipse(m, cv::Point(200, 300), cv::Size(40, 120), 0, 0, 360, 255, cv::FILLED);
  cv::ellipse(m, cv::Point(600, 100), cv::Size(10, 30), 0, 0, 360, 255, cv::FILLED);
  cv::circle(m, cv::Point(700, 500), 5, 255, cv::FILLED);  // 80 px^2 of noise
  return m;
}
}  // namespace

TEST(FigureSelection, FarPersonBesideANearOneIsAFigureWhenTheMinimumIsRelativeToTheImage)
{
  const cv::Mat m = nearAndFarPerson();
  const PreprocessParams p;
  const auto by_image = preprocessFigures(m, p, 12, 0.0, {}, 0.0, 0.002);
  ASSERT_EQ(by_image.size(), 2u) << "the near and the far person; not the noise";
  EXPECT_LT(by_image[1].figure_box.height, 70);
  // Relative to the largest blob (the old rule, 0.25) the far person is dropped: the check can fail.
  EXPECT_EQ(preprocessFigures(m, p, 12, 0.25, {}, 0.0, 0.0).size(), 1u);
}

TEST(FigureSelection, HeldTrackWhoseBlobIsGoneIsPublishedBelowConfidenceOneTenth)
{
  Pipeline pipeline;
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::ellipse(m, cv::Point(160, 120), cv::Size(20, 70), 0, 0, 360, 255, cv::FILLED);
  FrameResult r;
  for (int i = 0; i < 6; ++i)
    r = pipeline.process(m, i * 0.1);
  ASSERT_EQ(r.figures.size(), 1u);
  ASSERT_GE(r.figures[0].torso.confidence, 0.1f) << "a tracked figure is reported with confidence";
  for (int i = 6; i < 12; ++i)
  {
    r = pipeline.process(cv::Mat::zeros(240, 320, CV_8UC1), i * 0.1);
    ASSERT_EQ(r.figures.size(), 1u) << "the track is held, frame " << i;
    EXPECT_EQ(r.figures[0].state, TrackState::Held);
    EXPECT_LT(r.figures[0].torso.confidence, 0.1f) << "frame " << i;
  }
}

// vtest G at 265, H at 225 and 275 (issue 15): a walker's head seen forward of the trunk for a frame or two is
// outside the column the figure's top is read in, the top is read at the shoulders and the box drops by a sixth of
// the figure. With box_median_frames the box's edges that jump are put back at the track's median.
namespace
{
cv::Mat walkerHeadForward(int cx, bool forward)
{
  cv::Mat m = test::stickFigure(cx, 110, cv::Size(640, 240));
  if (forward)
  {
    cv::circle(m, cv::Point(cx, 50), 15, 0, cv::FILLED);  // the head and neck leave the column ...
    cv::line(m, cv::Point(cx, 60), cv::Point(cx, 70), 0, 11);
    cv::circle(m, cv::Point(cx - 40, 50), 14, 255, cv::FILLED);  // ... and are seen forward, as high
    cv::line(m, cv::Point(cx - 12, 68), cv::Point(cx - 32, 58), 255, 10);
  }
  return m;
}
}  // namespace

TEST(FigureTracking, ATorsoBoxEdgeThatJumpsForAFrameIsPutBackAtTheTracksMedian)
{
  float jump[2] = {0.f, 0.f};  // the box top's largest move in the two frames, without and with the median
  for (int on = 0; on < 2; ++on)
  {
    PipelineParams params;
    params.figures.box_median_frames = on ? 5 : 0;
    Pipeline pipeline(params);
    float top = 0.f, height = 0.f;
    for (int i = 0; i < 12; ++i)
    {
      const bool forward = i == 8 || i == 9;
      const FrameResult r = pipeline.process(walkerHeadForward(150 + 4 * i, forward), i * kDt);
      ASSERT_EQ(r.figures.size(), 1u);
      const cv::Rect2f& box = r.figures[0].torso.box;
      ASSERT_GT(box.area(), 0.f);
      if (i == 7)
      {
        top = box.y;
        height = box.height;
      }
      if (forward)
        jump[on] = std::max(jump[on], std::abs(box.y - top));
      if (i == 11)
      {
        EXPECT_NEAR(box.y, top, 0.5f) << "the head back in its column: the frame's own box again";
        EXPECT_NEAR(box.height, height, 0.5f);
      }
    }
  }
  // The figure is 188 px tall: the top moves 0.11 of it (over box_median_tolerance 0.08), the bottom 0.07 (kept).
  EXPECT_GT(jump[0], 15.f) << "without the median the box top drops to the shoulders";
  EXPECT_LT(jump[1], 1.f) << "with it the top stays where the track's last frames had it";
}

}  // namespace torso_tracker
