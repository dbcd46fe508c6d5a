// The torso segment cut along the torso box: what lies beside it becomes an arm, below it a leg each, above
// it the neck; the links and the torso index follow the new order.
#include <torso_tracker/pipeline.hpp>
#include <torso_tracker/torso_carving.hpp>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace torso_tracker;

namespace
{
// One segment: the outline of a mask's largest blob, as the segmentation gives it.
Segmentation oneSegment(const cv::Mat& mask)
{
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  Segmentation seg;
  Segment s;
  for (const cv::Point& p : contours.at(0))
  {
    s.outline.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
    s.samples.push_back(s.outline.back());
  }
  s.area = cv::contourArea(s.outline);
  s.ball_radius = 20.f;  // a 40 px wide torso
  const cv::Rect b = cv::boundingRect(contours.at(0));
  s.box = cv::Rect2f(static_cast<float>(b.x), static_cast<float>(b.y), static_cast<float>(b.width - 1),
                     static_cast<float>(b.height - 1));
  const cv::Moments m = cv::moments(mask, true);
  s.centroid = cv::Point2f(static_cast<float>(m.m10 / m.m00), static_cast<float>(m.m01 / m.m00));
  s.label = "torso";
  seg.segments.push_back(s);
  seg.figure_area = s.area;
  return seg;
}

Segment outlineOf(const cv::Mat& mask, const std::string& label)
{
  Segment s = oneSegment(mask).segments[0];
  s.label = label;
  return s;
}

// The box of a 40 px wide torso at x 80-119, row 60 down, whose carving box (a tenth of its width inside each side)
// runs along the torso's sides: no flank strip is cut off.
const cv::Rect2f kTorsoAt60(75, 60, 50, 60);

// A torso segment of 40 x 60 px at (80, 60) that also holds `extra` (a piece the flow left it), and a head segment
// of radius 9 px centred at head_at.
Segmentation torsoAndHead(const cv::Rect& extra, const cv::Point& head_at)
{
  cv::Mat torso = cv::Mat::zeros(200, 200, CV_8UC1), head = torso.clone();
  cv::rectangle(torso, cv::Rect(80, 60, 40, 60), 255, cv::FILLED);
  cv::rectangle(torso, extra, 255, cv::FILLED);
  cv::circle(head, head_at, 9, 255, cv::FILLED);
  Segmentation seg;
  seg.segments = {outlineOf(torso, "torso"), outlineOf(head, "head")};
  seg.segments[1].ball_radius = 9.f;
  seg.figure_area = seg.segments[0].area + seg.segments[1].area;
  return seg;
}

int countLabel(const Segmentation& seg, const std::string& label)
{
  int n = 0;
  for (const Segment& s : seg.segments)
    n += s.label == label;
  return n;
}
}  // namespace

TEST(TorsoCarving, ArmAgainstTheSideAndTwoLegsBelowBecomeTheirOwnSegments)
{
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::rectangle(m, cv::Rect(80, 40, 40, 60), 255, cv::FILLED);   // torso 40 x 60
  cv::rectangle(m, cv::Rect(120, 40, 10, 50), 255, cv::FILLED);  // an arm against its right side
  cv::rectangle(m, cv::Rect(82, 100, 14, 40), 255, cv::FILLED);  // two legs below, 8 px apart
  cv::rectangle(m, cv::Rect(104, 100, 14, 40), 255, cv::FILLED);
  const CarvedTorso c = carveTorso(oneSegment(m), 0, cv::Rect2f(80, 40, 40, 60), 0.01, true);
  ASSERT_EQ(c.segmentation.segments.size(), 5u);
  const Segment& torso = c.segmentation.segments.at(static_cast<size_t>(c.torso_index));
  EXPECT_EQ(torso.label, "torso");
  // The cut runs 4 px inside the box's sides and 6 px below it: the right 4 px strip goes with the arm, the left
  // one (0.2 x 20 px, as wide as kMinArmWidth: on the generator's figures such a strip is more often an arm
  // against the body than the torso's flank) is an arm piece of its own; the legs' top 6 rows stay (the pelvis).
  EXPECT_NEAR(torso.box.x, 84.f, 1.f);
  EXPECT_NEAR(torso.box.width, 31.f, 1.5f);
  EXPECT_NEAR(torso.area, 40.0 * 60.0 - 8.0 * 60.0 + 2.0 * 14.0 * 6.0, 60.0);
  EXPECT_EQ(countLabel(c.segmentation, "arm"), 2);
  EXPECT_EQ(countLabel(c.segmentation, "leg"), 2);
  for (const Segment& s : c.segmentation.segments)
    if (s.label == "arm")
      EXPECT_TRUE(std::abs(s.box.x - 116.f) <= 1.f || std::abs(s.box.x - 80.f) <= 1.f) << s.box;
  // Sorted by area, each new piece linked to the torso.
  for (size_t i = 1; i < c.segmentation.segments.size(); ++i)
    EXPECT_GE(c.segmentation.segments[i - 1].area, c.segmentation.segments[i].area);
  ASSERT_EQ(c.segmentation.links.size(), 4u);
  for (const SegmentLink& l : c.segmentation.links)
    EXPECT_TRUE(l.a == c.torso_index || l.b == c.torso_index);
  size_t samples = 0;
  for (const Segment& s : c.segmentation.segments)
    samples += s.samples.size();
  EXPECT_EQ(samples, oneSegment(m).segments[0].samples.size());  // every contour sample kept, once
}

TEST(TorsoCarving, ASegmentInsideItsBoxIsUnchanged)
{
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::rectangle(m, cv::Rect(80, 40, 40, 60), 255, cv::FILLED);
  const Segmentation seg = oneSegment(m);
  const CarvedTorso c = carveTorso(seg, 0, cv::Rect2f(78, 38, 45, 65), 0.01, true);
  ASSERT_EQ(c.segmentation.segments.size(), 1u);
  EXPECT_EQ(c.torso_index, 0);
  EXPECT_EQ(c.segmentation.segments[0].outline.size(), seg.segments[0].outline.size());
}

TEST(TorsoCarving, PiecesSmallerThanTheMinimumStayWithTheTorso)
{
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::rectangle(m, cv::Rect(80, 40, 40, 60), 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(120, 60, 8, 6), 255, cv::FILLED);  // a bump: 48 px, 2 % of the figure
  // The box's inset sides fall on the torso's columns 80 and 119.6.
  const cv::Rect2f box(75.5f, 40.f, 49.f, 60.f);
  EXPECT_EQ(carveTorso(oneSegment(m), 0, box, 0.05, true).segmentation.segments.size(), 1u);
  EXPECT_EQ(carveTorso(oneSegment(m), 0, box, 0.01, true).segmentation.segments.size(), 2u);
}

TEST(TorsoCarving, WithoutLabelsOnlyTheTorsoIsNamed)
{
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::rectangle(m, cv::Rect(80, 40, 40, 100), 255, cv::FILLED);
  const CarvedTorso c = carveTorso(oneSegment(m), 0, cv::Rect2f(80, 40, 40, 60), 0.01, false);
  ASSERT_EQ(c.segmentation.segments.size(), 4u);  // the torso, its flank strips, the part below the box
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(c.segmentation.segments[static_cast<size_t>(i)].label, i == c.torso_index ? "torso" : "");
}

TEST(TorsoCarving, LegsInOneColumnWithTheTorsoAreCutOffAtThePelvisThroughThePipeline)
{
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::circle(m, cv::Point(160, 40), 14, 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(138, 56, 44, 70), 255, cv::FILLED);  // torso
  cv::rectangle(m, cv::Rect(130, 58, 8, 60), 255, cv::FILLED);   // thin arms against its sides
  cv::rectangle(m, cv::Rect(182, 58, 8, 60), 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(142, 126, 36, 40), 255, cv::FILLED);  // thighs together, then two shins
  cv::rectangle(m, cv::Rect(142, 166, 15, 44), 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(163, 166, 15, 44), 255, cv::FILLED);
  Pipeline pipeline{PipelineParams()};
  FrameResult r;
  for (int i = 0; i < 3; ++i)
    r = pipeline.process(m, 0.1 * i);
  ASSERT_TRUE(r.ok);
  ASSERT_TRUE(r.torso.valid);
  ASSERT_GE(r.torso.segment_index, 0);
  const Segment& torso = r.segmentation.segments.at(static_cast<size_t>(r.torso.segment_index));
  EXPECT_EQ(torso.label, "torso");
  EXPECT_EQ(countLabel(r.segmentation, "torso"), 1);
  const cv::Rect2f& b = r.torso.box;
  EXPECT_LE(torso.box.br().y, b.y + 1.133f * b.height + 1.f) << "box " << b << ", torso segment " << torso.box;
  for (const Segment& s : r.segmentation.segments)
    if (s.box.y >= b.br().y)
      EXPECT_EQ(s.label, "leg") << s.box;
}

TEST(TorsoCarving, RaisedArmsJoinedToTheHeadBecomeArms)
{
  cv::Mat torso = cv::Mat::zeros(200, 200, CV_8UC1), head = torso.clone();
  cv::rectangle(torso, cv::Rect(80, 60, 40, 60), 255, cv::FILLED);
  cv::circle(head, cv::Point(100, 48), 9, 255, cv::FILLED);
  cv::rectangle(head, cv::Rect(70, 20, 60, 8), 255, cv::FILLED);  // both forearms over the head
  cv::rectangle(head, cv::Rect(96, 20, 8, 30), 255, cv::FILLED);
  Segmentation seg;
  seg.segments = {outlineOf(torso, "torso"), outlineOf(head, "head")};
  seg.segments[0].ball_radius = 20.f;
  seg.figure_area = seg.segments[0].area + seg.segments[1].area;
  const CarvedTorso c = carveTorso(seg, 0, kTorsoAt60, 0.01, true);
  EXPECT_EQ(c.segmentation.segments[static_cast<size_t>(c.torso_index)].label, "torso");
  ASSERT_EQ(countLabel(c.segmentation, "head"), 1);
  EXPECT_EQ(countLabel(c.segmentation, "arm"), 2);
  for (const Segment& s : c.segmentation.segments)
    if (s.label == "head")  // the box's central 0.6: columns 85-114
    {
      EXPECT_GE(s.box.x, 85.f);
      EXPECT_LE(s.box.br().x, 115.f);
    }
}

TEST(TorsoCarving, AForearmRaisedBesideTheHeadFromTheTorsoIsAnArmNotASecondHead)
{
  // The torso segment carries a forearm that rises from its right shoulder past the head; the head is a segment
  // of its own. The torso's cut calls the forearm (above the box) "head": beside the box's central columns and
  // thinner than the head, it is an arm.
  const CarvedTorso c = carveTorso(torsoAndHead(cv::Rect(110, 10, 10, 50), cv::Point(100, 48)), 0, kTorsoAt60, 0.01, true);
  ASSERT_EQ(countLabel(c.segmentation, "head"), 1);
  ASSERT_EQ(countLabel(c.segmentation, "arm"), 1);
  for (const Segment& s : c.segmentation.segments)
  {
    if (s.label == "head")
    {
      EXPECT_NEAR(s.centroid.x, 100.f, 1.f);
    }
    if (s.label == "arm")
    {
      EXPECT_GT(s.centroid.x, 110.f);
    }
  }
}

TEST(TorsoCarving, ANeckAboveTheBoxUnderTheHeadStaysHead)
{
  // The torso's cut leaves the neck above the box, under a head segment of its own: both are head (the neck lies
  // over the box's central columns).
  const CarvedTorso c = carveTorso(torsoAndHead(cv::Rect(95, 45, 10, 15), cv::Point(100, 36)), 0, kTorsoAt60, 0.01, true);
  EXPECT_EQ(countLabel(c.segmentation, "head"), 2);
  EXPECT_EQ(countLabel(c.segmentation, "arm"), 0);
}

TEST(TorsoCarving, ANarrowHeadIsLeftAlone)
{
  cv::Mat torso = cv::Mat::zeros(200, 200, CV_8UC1), head = torso.clone();
  cv::rectangle(torso, cv::Rect(80, 60, 40, 60), 255, cv::FILLED);
  cv::circle(head, cv::Point(100, 48), 11, 255, cv::FILLED);  // 23 px: narrower than kWideHead of the box
  Segmentation seg;
  seg.segments = {outlineOf(torso, "torso"), outlineOf(head, "head")};
  seg.segments[0].ball_radius = 20.f;
  seg.figure_area = seg.segments[0].area + seg.segments[1].area;
  const CarvedTorso c = carveTorso(seg, 0, kTorsoAt60, 0.01, true);
  EXPECT_EQ(c.segmentation.segments.size(), 2u);
}

TEST(TorsoCarving, ALeaningBodyIsCarvedInItsOwnFrameSoItsLegsAreLegs)
{
  // A 40 x 60 torso with a 30 px wide leg column below it, the whole body leaning 40 degrees (its top towards
  // +x) about the torso's centre. Carved along its box in the body's frame, the column is one "leg"; the
  // bounding box of that box would put it beside the torso: an "arm".
  const cv::Point2f pivot(100.f, 100.f);
  const float lean = static_cast<float>(40.0 * CV_PI / 180.0), c = std::cos(lean), s = std::sin(lean);
  auto toImage = [&](float x, float y) {
    const cv::Point2f d(x - pivot.x, y - pivot.y);
    return cv::Point(cvRound(pivot.x + c * d.x - s * d.y), cvRound(pivot.y + s * d.x + c * d.y));
  };
  cv::Mat m = cv::Mat::zeros(240, 240, CV_8UC1);
  for (const cv::Rect2f& r : {cv::Rect2f(80, 70, 40, 60), cv::Rect2f(85, 129, 30, 50)})
  {
    const std::vector<cv::Point> corners{toImage(r.x, r.y), toImage(r.x + r.width, r.y),
                                         toImage(r.x + r.width, r.y + r.height), toImage(r.x, r.y + r.height)};
    cv::fillConvexPoly(m, corners, 255);
  }
  const Segmentation seg = oneSegment(m);
  const CarvedTorso out = carveTorso(seg, 0, cv::Rect2f(75, 70, 50, 60), 0.01, true, lean, pivot);  // inset on 80, 120
  ASSERT_GE(out.segmentation.segments.size(), 2u);
  EXPECT_EQ(countLabel(out.segmentation, "leg"), 1);
  EXPECT_EQ(countLabel(out.segmentation, "arm"), 0);
  for (const Segment& piece : out.segmentation.segments)
    if (piece.label == "leg")
    {
      const cv::Point expected = toImage(100.f, 160.f);  // the column's centre
      EXPECT_NEAR(piece.centroid.x, expected.x, 5.f);
      EXPECT_NEAR(piece.centroid.y, expected.y, 5.f);
    }
  EXPECT_EQ(out.segmentation.segments[static_cast<size_t>(out.torso_index)].label, "torso");
}

namespace
{
// carveTorso of `seg` (torso first) along the box (80, 40, 40, 60): the torso gains more than `gain` px and
// `count` segments labelled `label` remain; without labels (the thesis's segments) nothing moves between segments.
CarvedTorso carvedClaiming(const std::vector<cv::Mat>& masks, const std::vector<std::string>& labels, float ball_radius,
                           const std::string& label, int count, double gain)
{
  Segmentation seg;
  for (size_t i = 0; i < masks.size(); ++i)
  {
    seg.segments.push_back(outlineOf(masks[i], labels[i]));
    seg.figure_area += seg.segments.back().area;
  }
  seg.segments[0].ball_radius = ball_radius;
  const cv::Rect2f box(80, 40, 40, 60);
  const CarvedTorso c = carveTorso(seg, 0, box, 0.01, true);
  const Segment& t = c.segmentation.segments[static_cast<size_t>(c.torso_index)];
  EXPECT_EQ(t.label, "torso");
  EXPECT_GT(t.area, seg.segments[0].area + gain);
  EXPECT_EQ(countLabel(c.segmentation, label), count);
  const CarvedTorso plain = carveTorso(seg, 0, box, 0.01, false);
  EXPECT_NEAR(plain.segmentation.segments[static_cast<size_t>(plain.torso_index)].area, seg.segments[0].area, 1.0);
  return c;
}
}  // namespace

TEST(TorsoCarving, ThePelvisWedgeACrotchCutGaveALegGoesBackToTheTorso)
{
  // The flow cut the left leg from the hip's flank (row 100) while the box, lowered by 0.133, reaches row 108:
  // the leg's rows 100-107 are pelvis.
  cv::Mat torso = cv::Mat::zeros(200, 200, CV_8UC1), leg = torso.clone(), other = torso.clone();
  cv::rectangle(torso, cv::Rect(84, 40, 32, 60), 255, cv::FILLED);  // within the carving box x 84-116
  cv::rectangle(torso, cv::Rect(100, 100, 16, 6), 255, cv::FILLED);
  cv::rectangle(leg, cv::Rect(80, 100, 18, 50), 255, cv::FILLED);
  cv::rectangle(other, cv::Rect(102, 106, 18, 44), 255, cv::FILLED);
  const CarvedTorso c = carvedClaiming({torso, leg, other}, {"torso", "leg", "leg"}, 20.f, "leg", 2, 80.0);  // 18 x 6 px
  for (const Segment& s : c.segmentation.segments)
    if (s.label == "leg")
      EXPECT_GE(s.box.y, 105.f);  // each leg starts below the pelvis
}

TEST(TorsoCarving, TheTorsosColumnsAnArmSegmentReachedIntoGoBackToTheTorso)
{
  // The flow's boundary between the torso and the right arm ran through the torso's columns: the arm segment
  // holds x 110-115 of rows 40-69, inside the carving box (x 84-116, the box narrowed by a tenth a side).
  cv::Mat torso = cv::Mat::zeros(200, 200, CV_8UC1), arm = torso.clone();
  cv::rectangle(torso, cv::Rect(84, 40, 26, 60), 255, cv::FILLED);
  cv::rectangle(torso, cv::Rect(110, 70, 6, 30), 255, cv::FILLED);
  cv::rectangle(arm, cv::Rect(110, 40, 20, 30), 255, cv::FILLED);
  const CarvedTorso c = carvedClaiming({torso, arm}, {"torso", "arm"}, 13.f, "arm", 1, 150.0);  // the 6 x 30 px strip
  for (const Segment& s : c.segmentation.segments)
    if (s.label == "arm")
      EXPECT_GE(s.box.x, 115.f);  // the arm starts at the carving box's side
}
