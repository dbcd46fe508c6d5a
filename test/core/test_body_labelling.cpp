// Full-body labelling (thesis 6.1): location confidence and segment integration.
#include "shapes.hpp"

#include <torso_tracker/body_labelling.hpp>
#include <torso_tracker/pipeline.hpp>

#include <gtest/gtest.h>

#include <map>

using namespace torso_tracker;

TEST(LocationConfidence, WorkedWindowGivesOneMinusSemOverMean)
{
  // Window: (0,0), (2,0), (0,2), (2,2): mean (1,1); every distance from it is sqrt(2), so mu = sigma = sqrt(2)
  // and SEM = sqrt(2) / 2. A new location at the mean (l = 0 <= t sigma): 1 - SEM / mu = 1 - 1/2 = 0.5.
  const std::deque<cv::Point2f> w{{0, 0}, {2, 0}, {0, 2}, {2, 2}};
  EXPECT_NEAR(locationConfidence({1, 1}, w, 1.0, 0.0), 0.5, 1e-6);
  // On the tolerance edge (l = t sigma = sqrt(2)) still accepted, beyond it 0.
  EXPECT_NEAR(locationConfidence({2, 2}, w, 1.0, 0.0), 0.5, 1e-6);
  EXPECT_EQ(locationConfidence({3.1f, 3.1f}, w, 1.0, 0.0), 0.0);
  // An empty window has nothing to contradict.
  EXPECT_EQ(locationConfidence({5, 5}, {}, 1.0, 0.0), 1.0);
}

TEST(LocationConfidence, FloorKeepsAStillPartAcceptable)
{
  const std::deque<cv::Point2f> still{{1, 1}, {1, 1}, {1, 1}};
  EXPECT_EQ(locationConfidence({1.05f, 1}, still, 2.0, 0.0), 0.0);  // sigma 0: any jitter rejected
  EXPECT_GT(locationConfidence({1.05f, 1}, still, 2.0, 0.15), 0.0);
}

namespace
{
std::map<std::string, int> labelCounts(const Segmentation& seg)
{
  std::map<std::string, int> n;
  for (const auto& s : seg.segments)
    ++n[s.label];
  return n;
}

// The labels of the segment graph, without the carving of the torso segment (test_torso_carving.cpp).
PipelineParams graphOnly()
{
  PipelineParams p;
  p.carve_torso = false;
  return p;
}
}  // namespace

TEST(BodyLabelling, StickFigureGetsTorsoHeadTwoArmsTwoLegs)
{
  Pipeline pipeline(graphOnly());
  const FrameResult r = pipeline.process(test::stickFigure(), 0.0);
  ASSERT_TRUE(r.ok);
  const auto n = labelCounts(r.segmentation);
  EXPECT_EQ(n.at("torso"), 1);
  EXPECT_EQ(n.at("head"), 1);
  EXPECT_EQ(n.at("arm"), 2);
  EXPECT_EQ(n.at("leg"), 2);
  for (const auto& s : r.segmentation.segments)
  {
    if (s.label == "head")
      EXPECT_LT(s.centroid.y, 65.f);
    if (s.label == "leg")
      EXPECT_GT(s.centroid.y, 150.f);
  }
}

TEST(BodyLabelling, LabelsFollowTheFigureOverASequenceNotTheAreaRank)
{
  // The figure walks right; the head's area rank changes when it grows, its label must not.
  Pipeline pipeline(graphOnly());
  for (int i = 0; i < 12; ++i)
  {
    cv::Mat m = test::stickFigure(120 + 4 * i, 110);
    if (i % 2)
      cv::circle(m, {120 + 4 * i, 44}, 18, 255, cv::FILLED);  // a big head on odd frames: a different rank
    const FrameResult r = pipeline.process(m, i / 30.0);
    ASSERT_TRUE(r.ok);
    int heads = 0;
    for (const auto& s : r.segmentation.segments)
      if (s.label == "head")
      {
        ++heads;
        EXPECT_NEAR(s.centroid.x, 120 + 4 * i, 4.0) << "frame " << i;
        EXPECT_LT(s.centroid.y, 65.f) << "frame " << i;
      }
    EXPECT_EQ(heads, 1) << "frame " << i;
  }
}

TEST(BodyLabelling, NoTorsoMeansNoLabels)
{
  Segmentation seg;
  seg.segments.resize(2);
  BodyLabeller labeller;
  labeller.label(seg, TorsoEstimate());
  for (const auto& s : seg.segments)
    EXPECT_TRUE(s.label.empty());
}

TEST(BodyLabelling, RaisedHandsAboveTheShouldersAreArmsNotASecondHead)
{
  cv::Mat m = test::stickFigure();
  // Both forearms raised over the head, hands near the centre line.
  cv::line(m, {138, 80}, {150, 20}, 255, 9);
  cv::line(m, {182, 80}, {170, 20}, 255, 9);
  Pipeline pipeline(graphOnly());
  const FrameResult r = pipeline.process(m, 0.0);
  ASSERT_TRUE(r.ok);
  const auto n = labelCounts(r.segmentation);
  EXPECT_LE(n.count("head") ? n.at("head") : 0, 1);
}
