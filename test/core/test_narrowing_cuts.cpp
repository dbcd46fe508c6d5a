// The Narrowing rule: cuts at narrowings (armpit, neck), at branchings (a crotch whose legs are as wide as
// the pelvis) and at the hip line of legs that are one column; the segment links form a tree.
#include "shapes.hpp"

#include <torso_tracker/pipeline.hpp>

#include <gtest/gtest.h>

using namespace torso_tracker;

namespace
{
Segmentation narrowingSegments(const cv::Mat& mask)
{
  PipelineParams p;
  p.segmentation.merge_rule = MergeRule::Narrowing;
  return Pipeline(p).segment(mask);
}

float bottom(const Segment& s)
{
  return s.box.y + s.box.height;
}
}  // namespace

TEST(NarrowingCuts, BarOnTheSideOfABlockIsCutAtItsRoot)
{
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(m, cv::Rect(100, 60, 70, 110), 255, cv::FILLED);   // the body: 70 px wide
  cv::rectangle(m, cv::Rect(170, 80, 70, 14), 255, cv::FILLED);    // an arm: 14 px thick, 70 long
  const Segmentation seg = narrowingSegments(m);
  ASSERT_EQ(seg.segments.size(), 2u);
  const Segment& arm = seg.segments[1];
  EXPECT_NEAR(arm.box.x, 170.f, 4.f);           // cut where the bar leaves the block
  EXPECT_NEAR(arm.box.x + arm.box.width, 240.f, 2.f);
  EXPECT_NEAR(arm.box.height, 14.f, 4.f);  // the root chord ends on the block's corner samples
  ASSERT_EQ(seg.links.size(), 1u);
  EXPECT_NEAR(seg.links[0].length, 14.f, 4.f);  // the chord across the bar's root
}

TEST(NarrowingCuts, LegsAsWideAsThePelvisAreCutAtTheCrotch)
{
  // A 50 px wide body with two 34 px wide legs splayed from its bottom: no narrowing (34 / 50), a branching.
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(m, cv::Rect(135, 20, 50, 110), 255, cv::FILLED);
  cv::line(m, {150, 125}, {120, 205}, 255, 34);
  cv::line(m, {170, 125}, {200, 205}, 255, 34);
  const Segmentation seg = narrowingSegments(m);
  ASSERT_GE(seg.segments.size(), 3u);
  // The body (the largest segment) stops near the crotch (y 130-140) instead of running down a leg; what
  // is below it, left and right, is legs.
  EXPECT_LT(bottom(seg.segments[0]), 165.f);
  int left = 0, right = 0;
  for (size_t i = 1; i < seg.segments.size(); ++i)
  {
    EXPECT_GT(seg.segments[i].centroid.y, 140.f);
    (seg.segments[i].centroid.x < 160.f ? left : right) += 1;
  }
  EXPECT_GE(left, 1);
  EXPECT_GE(right, 1);
}

TEST(NarrowingCuts, OneColumnOfLegsIsCutAtTheHipLine)
{
  // A body 44 px wide on a 34 px wide column of legs (legs together in profile): neither a narrowing nor a
  // branching; the torso's region would reach the feet, so it is cut near hip_height of the figure.
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(m, cv::Rect(138, 20, 44, 100), 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(143, 120, 34, 100), 255, cv::FILLED);
  const Segmentation seg = narrowingSegments(m);
  ASSERT_EQ(seg.segments.size(), 2u);
  const float h = 200.f, line = 220.f - 0.45f * h;  // 130
  const Segment& legs = seg.segments[0].centroid.y > seg.segments[1].centroid.y ? seg.segments[0] : seg.segments[1];
  EXPECT_NEAR(legs.box.y, line, 0.1f * h);
  EXPECT_NEAR(bottom(legs), 220.f, 2.f);
}

TEST(NarrowingCuts, StickFigureGivesTorsoHeadArmsAndLegsLinkedAsATree)
{
  const Segmentation seg = narrowingSegments(test::stickFigure());
  ASSERT_EQ(seg.segments.size(), 6u);
  EXPECT_EQ(seg.links.size(), seg.segments.size() - 1);  // connected, no cycle
  const Segment& torso = seg.segments[0];
  EXPECT_NEAR(torso.centroid.x, 160.0, 3.0);
  EXPECT_NEAR(torso.centroid.y, 110.0, 6.0);
  // Every other segment hangs off the torso directly.
  for (const auto& l : seg.links)
    EXPECT_EQ(l.a, 0);
}

TEST(NarrowingCuts, ABlobWithBumpsIsOneSegment)
{
  // Short bumps (shorter than their base is wide) are not limbs.
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::ellipse(m, {160, 120}, {60, 80}, 0, 0, 360, 255, cv::FILLED);
  for (int k = 0; k < 6; ++k)
    cv::circle(m, {160 + static_cast<int>(62 * std::cos(k)), 120 + static_cast<int>(82 * std::sin(k))}, 8, 255,
               cv::FILLED);
  const Segmentation seg = narrowingSegments(m);
  EXPECT_EQ(seg.segments.size(), 1u);
}

TEST(NarrowingCuts, APelvisBetweenAWaistAndTwoLegsStaysWithTheTorso)
{
  // A 70 px wide torso on a 38 px wide pelvis (a narrowing: the waist), two 14 px legs splayed from the pelvis.
  // The waist's cut would leave the pelvis a region of its own between the torso and the legs' cuts: it is torso.
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(m, cv::Rect(125, 20, 70, 120), 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(141, 140, 38, 16), 255, cv::FILLED);
  cv::line(m, {150, 152}, {128, 212}, 255, 14);
  cv::line(m, {170, 152}, {192, 212}, 255, 14);
  const Segmentation seg = narrowingSegments(m);
  ASSERT_GE(seg.segments.size(), 3u);
  EXPECT_GT(bottom(seg.segments[0]), 150.f);  // the torso reaches the crotch (y 156)
  EXPECT_LT(bottom(seg.segments[0]), 175.f);  // and does not run down a leg
  int legs = 0;
  for (size_t i = 1; i < seg.segments.size(); ++i)
    legs += seg.segments[i].centroid.y > 160.f;
  EXPECT_GE(legs, 2);
}
