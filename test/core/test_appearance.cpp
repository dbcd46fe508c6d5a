// Appearance (issue 15): the colours of a figure in the camera image, and what they do in the association of
// figures to tracks (people who cross or meet keep their ids).
#include <torso_tracker/appearance.hpp>
#include <torso_tracker/figure_tracking.hpp>
#include <torso_tracker/pipeline.hpp>

#include "shapes.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <vector>

using namespace torso_tracker;

namespace
{
constexpr double kDt = 1.0 / 30.0;
const cv::Size kCanvas(640, 240);

struct Clothes
{
  cv::Scalar shirt, trousers;
};
const Clothes kRedBlue{cv::Scalar(40, 40, 200), cv::Scalar(160, 60, 30)};
const Clothes kWhiteBlack{cv::Scalar(230, 230, 230), cv::Scalar(30, 30, 30)};

// Paints a stick figure at x into the silhouette and the BGR image (shirt above the torso's centre row).
void paint(int x, const Clothes& c, cv::Mat& silhouette, cv::Mat& colour)
{
  const cv::Mat m = test::stickFigure(x, 110, kCanvas);
  cv::Mat upper = m.clone(), lower = m.clone();
  upper.rowRange(110, m.rows).setTo(0);
  lower.rowRange(0, 110).setTo(0);
  colour.setTo(c.shirt, upper);
  colour.setTo(c.trousers, lower);
  cv::bitwise_or(silhouette, m, silhouette);
}

// Two people: A (red and blue) at x_a, B (white and black, drawn over A) at x_b, on a grey-green background.
void scene(int x_a, int x_b, cv::Mat& silhouette, cv::Mat& colour)
{
  silhouette = cv::Mat::zeros(kCanvas, CV_8UC1);
  colour = cv::Mat(kCanvas, CV_8UC3, cv::Scalar(90, 120, 100));
  paint(x_a, kRedBlue, silhouette, colour);
  paint(x_b, kWhiteBlack, silhouette, colour);
}

std::vector<cv::Point> outline(const cv::Mat& m)
{
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(m.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  return contours.empty() ? std::vector<cv::Point>() : contours.front();
}

Appearance appearanceAt(int x, const Clothes& c)
{
  cv::Mat silhouette = cv::Mat::zeros(kCanvas, CV_8UC1), colour(kCanvas, CV_8UC3, cv::Scalar(90, 120, 100));
  paint(x, c, silhouette, colour);
  return measureAppearance(colour, silhouette, outline(silhouette));
}

const FigureResult* byId(const FrameResult& r, int id)
{
  for (const FigureResult& f : r.figures)
    if (f.track_id == id)
      return &f;
  return nullptr;
}

float centreX(const FigureResult& f)
{
  return f.figure_box.x + f.figure_box.width / 2.f;
}

// A walks right from 100, B left from 540, 8 px a frame each, until they meet (40 px apart: one blob); they
// stand there `stand` frames and walk back the way they came. Returns the frames' ids of the figure left and
// right, first and last frame: {left id at 0, right id at 0, left id at the end, right id at the end}.
std::vector<int> meetAndTurnBack(Pipeline& pipeline, bool with_colour, int stand = 10)
{
  const int approach = 24, frames = 2 * approach + stand;
  std::vector<int> ids(4, 0);
  for (int i = 0; i < frames; ++i)
  {
    const int step = i < approach ? i : i < approach + stand ? approach : frames - 1 - i;
    cv::Mat silhouette, colour;
    scene(100 + 8 * step, 540 - 8 * step, silhouette, colour);
    const FrameResult r = pipeline.process(silhouette, i * kDt, with_colour ? colour : cv::Mat());
    EXPECT_TRUE(r.ok) << r.error;
    if (i != 0 && i != frames - 1)
      continue;
    std::vector<const FigureResult*> seen;
    for (const FigureResult& f : r.figures)
      if (f.state == TrackState::Tracked)
        seen.push_back(&f);
    EXPECT_EQ(seen.size(), 2u) << "frame " << i;
    if (seen.size() != 2u)
      continue;
    const bool first_left = centreX(*seen[0]) < centreX(*seen[1]);
    ids[i == 0 ? 0 : 2] = seen[first_left ? 0 : 1]->track_id;
    ids[i == 0 ? 1 : 3] = seen[first_left ? 1 : 0]->track_id;
  }
  return ids;
}
}  // namespace

TEST(Appearance, AFigureIsNearItselfElsewhereAndFarFromOneInOtherClothes)
{
  const Appearance a = appearanceAt(150, kRedBlue), a_moved = appearanceAt(400, kRedBlue),
                   b = appearanceAt(150, kWhiteBlack);
  ASSERT_TRUE(a.valid() && a_moved.valid() && b.valid());
  EXPECT_LT(appearanceDistance(a, a_moved), 0.1);
  EXPECT_GT(appearanceDistance(a, b), 0.7);
  EXPECT_NEAR(appearanceDistance(a, b), appearanceDistance(b, a), 1e-9);
}

TEST(Appearance, ShirtAndTrousersAreToldApartFromTheSameColoursSwapped)
{
  const Appearance a = appearanceAt(150, kRedBlue), swapped = appearanceAt(150, {kRedBlue.trousers, kRedBlue.shirt});
  // One histogram of the whole figure would call them equal; the halves of the box are not exactly shirt and
  // trousers (the head is above the shirt, the hips below the torso's centre), hence not 1.
  EXPECT_GT(appearanceDistance(a, swapped), 0.5);
}

TEST(Appearance, WithoutAColourImageOrFigureThereIsNone)
{
  const cv::Mat silhouette = test::stickFigure(150, 110, kCanvas);
  cv::Mat grey(kCanvas, CV_8UC1, cv::Scalar(100));
  EXPECT_FALSE(measureAppearance(grey, silhouette, outline(silhouette)).valid());
  EXPECT_FALSE(measureAppearance(cv::Mat(kCanvas, CV_8UC3), silhouette, {}).valid());
  EXPECT_FALSE(measureAppearance(cv::Mat(cv::Size(320, 240), CV_8UC3), silhouette, outline(silhouette)).valid());
  EXPECT_LT(appearanceDistance(Appearance(), appearanceAt(150, kRedBlue)), 0.0);
}

TEST(Appearance, ATrackModelLearnsANewSightAtItsRate)
{
  const Appearance a = appearanceAt(150, kRedBlue), b = appearanceAt(150, kWhiteBlack);
  Appearance model;
  learnAppearance(model, a, 0.1);  // the first sight is the model
  EXPECT_LT(appearanceDistance(model, a), 1e-6);
  learnAppearance(model, Appearance(), 0.1);  // nothing seen: unchanged
  EXPECT_LT(appearanceDistance(model, a), 1e-6);
  learnAppearance(model, b, 0.1);
  EXPECT_LT(appearanceDistance(model, a), appearanceDistance(model, b));  // still mostly a
  for (size_t i = 0; i < model.upper.size(); ++i)
    EXPECT_NEAR(model.upper[i], 0.9f * a.upper[i] + 0.1f * b.upper[i], 1e-6f);
}

TEST(FigureAssociation, ColourDistanceAddsToTheCostAndGatesIt)
{
  FigureTrackingParams p;
  TrackPrediction t;
  t.centroid = cv::Point2f(100, 100);
  t.area = 1000;
  t.box = cv::Rect2f(75, 50, 50, 100);
  t.appearance = appearanceAt(150, kRedBlue);
  FigureObservation f;
  f.centroid = cv::Point2f(100, 130);
  f.area = 1000;
  f.box = cv::Rect2f(75, 80, 50, 100);
  const double shape_only = associationCost(t, f, p);  // 0.3 heights, no appearance on the figure
  EXPECT_NEAR(shape_only, 0.3, 1e-9);
  f.appearance = appearanceAt(150, kWhiteBlack);
  const double d = appearanceDistance(t.appearance, f.appearance);
  EXPECT_NEAR(associationCost(t, f, p), 0.3 + p.appearance_weight * d, 1e-9);
  p.appearance_gate = d - 0.01;  // too different: this figure cannot continue the track
  EXPECT_LT(associationCost(t, f, p), 0.0);
  p.appearance_weight = 0.0;  // off: position and size only, whatever the gate
  EXPECT_NEAR(associationCost(t, f, p), 0.3, 1e-9);
}

// The merge of two people of one size standing on one row is resolved by position only: people who meet and
// turn back come out where the other one was predicted, and swap ids. Their clothes keep them apart.
TEST(FigureTracking, TwoPeopleOfOneSizeWhoMeetAndTurnBackKeepTheirIdsByTheirColours)
{
  Pipeline with;
  const std::vector<int> ids = meetAndTurnBack(with, true);
  EXPECT_NE(ids[0], ids[1]);
  EXPECT_EQ(ids[2], ids[0]) << "A, who came from the left and went back there, keeps A's id";
  EXPECT_EQ(ids[3], ids[1]);
  Pipeline without;
  const std::vector<int> blind = meetAndTurnBack(without, false);
  EXPECT_EQ(blind[2], blind[1]) << "without colours the ids swap (what this test guards against)";
}

TEST(FigureTracking, TwoFiguresCrossingInOtherClothesKeepTheirIds)
{
  Pipeline pipeline;
  const int frames = 60;
  int id_a = 0, id_b = 0;
  for (int i = 0; i < frames; ++i)
  {
    const int x_a = 100 + 440 * i / (frames - 1), x_b = 540 - 440 * i / (frames - 1);
    cv::Mat silhouette, colour;
    scene(x_a, x_b, silhouette, colour);
    const FrameResult r = pipeline.process(silhouette, i * kDt, colour);
    ASSERT_TRUE(r.ok) << r.error;
    if (i == 0)
    {
      ASSERT_EQ(r.figures.size(), 2u);
      const bool first_left = centreX(r.figures[0]) < centreX(r.figures[1]);
      id_a = r.figures[first_left ? 0 : 1].track_id;
      id_b = r.figures[first_left ? 1 : 0].track_id;
    }
    if (std::abs(x_a - x_b) > 160 && i >= 3)
    {
      const FigureResult* a = byId(r, id_a);
      const FigureResult* b = byId(r, id_b);
      ASSERT_TRUE(a && b) << "frame " << i;
      EXPECT_NEAR(centreX(*a), x_a, 12.f) << "frame " << i;
      EXPECT_NEAR(centreX(*b), x_b, 12.f) << "frame " << i;
    }
  }
}

// A track lost where a person in other clothes comes into view is not that person's: with a colour gate the
// newcomer gets an id of its own (vtest: an id passed from a person behind the lamp post's sign to another).
TEST(FigureTracking, APersonInOtherClothesWhereATrackWasLostStartsANewTrack)
{
  PipelineParams params;
  params.figures.appearance_gate = 0.5;
  Pipeline pipeline(params);
  int first = 0;
  for (int i = 0; i < 12; ++i)
  {
    cv::Mat silhouette = cv::Mat::zeros(kCanvas, CV_8UC1), colour(kCanvas, CV_8UC3, cv::Scalar(90, 120, 100));
    paint(200 + 2 * i, i < 6 ? kRedBlue : kWhiteBlack, silhouette, colour);
    const FrameResult r = pipeline.process(silhouette, i * kDt, colour);
    ASSERT_TRUE(r.ok) << r.error;
    const FigureResult* seen = nullptr;
    for (const FigureResult& f : r.figures)
      if (f.state == TrackState::Tracked)
        seen = &f;
    ASSERT_NE(seen, nullptr) << "frame " << i;
    if (i == 0)
      first = seen->track_id;
    if (i < 6)
      EXPECT_EQ(seen->track_id, first) << "frame " << i;
    else
      EXPECT_NE(seen->track_id, first) << "frame " << i;
  }
}
