// Depth front end: learnt background, margin, holes, encodings, deprojection on synthetic depth images.
#include <torso_tracker/depth_silhouette.hpp>
#include <torso_tracker/torso_position.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace torso_tracker
{
namespace
{

const cv::Size kSize(160, 120);

// A wall at `wall` metres with Gaussian noise (sigma 5 mm), as 32FC1 metres.
cv::Mat wallFrame(double wall, int seed)
{
  cv::Mat noise(kSize, CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar(0), cv::Scalar(0.005));
  cv::Mat depth(kSize, CV_32FC1, cv::Scalar(wall));
  return depth + noise;
}

// A person-shaped mask (body rectangle and head disc) with its left edge at x.
cv::Mat personMask(int x)
{
  cv::Mat mask = cv::Mat::zeros(kSize, CV_8UC1);
  cv::rectangle(mask, cv::Rect(x, 40, 24, 70), cv::Scalar(255), cv::FILLED);
  cv::circle(mask, cv::Point(x + 12, 30), 9, cv::Scalar(255), cv::FILLED);
  return mask;
}

cv::Mat withPerson(const cv::Mat& frame, const cv::Mat& mask, double z)
{
  cv::Mat out = frame.clone();
  out.setTo(cv::Scalar(z), mask);
  return out;
}

cv::Mat toMillimetres(const cv::Mat& metres)
{
  cv::Mat mm;
  metres.convertTo(mm, CV_16UC1, 1000.0);
  return mm;
}

double iou(const cv::Mat& a, const cv::Mat& b)
{
  const double uni = cv::countNonZero(a | b);
  return uni > 0 ? cv::countNonZero(a & b) / uni : 1.0;
}

DepthSilhouetteParams quickParams()
{
  DepthSilhouetteParams p;
  p.init_frames = 10;
  p.init_stride = 1;
  return p;
}

void learnWall(DepthSilhouette& model, double wall)
{
  cv::Mat silhouette;
  for (int i = 0; i < model.params().init_frames * model.params().init_stride; ++i)
    model.apply(wallFrame(wall, i), silhouette);
  ASSERT_TRUE(model.initialised());
}

TEST(DepthSilhouette, PersonShapedCloserRegionBecomesForeground)
{
  DepthSilhouette model(quickParams());
  learnWall(model, 4.0);
  cv::Mat silhouette;
  const cv::Mat truth = personMask(60);
  model.apply(withPerson(wallFrame(4.0, 99), truth, 2.5), silhouette);
  ASSERT_EQ(silhouette.type(), CV_8UC1);
  EXPECT_GT(iou(silhouette, truth), 0.95);
}

TEST(DepthSilhouette, HolesOnTheFiguresOutlineAreFilledOnlyWhenAskedAndOnlyThere)
{
  const cv::Mat truth = personMask(60);
  cv::Mat frame = withPerson(wallFrame(4.0, 99), truth, 2.5);
  cv::Mat ring;
  cv::dilate(truth, ring, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
  ring = ring & ~truth;  // the 4-neighbours just outside the figure: no return, as at a depth edge
  frame.setTo(0.0f, ring);
  frame(cv::Rect(2, 2, 6, 6)).setTo(0.0f);  // holes far from the figure
  cv::Mat silhouettes[2];  // fill_edge_holes off, on
  for (const bool fill : {false, true})
  {
    DepthSilhouetteParams p = quickParams();
    p.close_size = 0;  // the closing fills the ring's concave corners by itself
    p.fill_edge_holes = fill;
    DepthSilhouette model(p);
    learnWall(model, 4.0);
    model.apply(frame, silhouettes[fill]);
    EXPECT_EQ(cv::countNonZero(silhouettes[fill](cv::Rect(2, 2, 6, 6))), 0);
  }
  // Off, only the closing reaches the ring (where it bridges the figure's concave corners); on, most of it
  // is foreground, and nothing else is added.
  EXPECT_LT(cv::countNonZero(silhouettes[0] & ring), cv::countNonZero(ring) / 5);
  EXPECT_GT(cv::countNonZero(silhouettes[1] & ring), cv::countNonZero(ring) / 2);
  EXPECT_EQ(cv::countNonZero(silhouettes[0] & ~silhouettes[1]), 0);
  EXPECT_EQ(cv::countNonZero(silhouettes[1] & ~silhouettes[0] & ~ring), 0);
}

TEST(DepthSilhouette, HolesAreNeverForeground)
{
  DepthSilhouette model(quickParams());
  learnWall(model, 4.0);
  cv::Mat frame = withPerson(wallFrame(4.0, 99), personMask(60), 2.5);
  frame(cv::Rect(60, 60, 24, 50)).setTo(std::numeric_limits<float>::quiet_NaN());
  frame(cv::Rect(0, 0, 40, 120)).setTo(0.0f);
  frame(cv::Rect(120, 0, 40, 120)).setTo(std::numeric_limits<float>::infinity());
  cv::Mat silhouette;
  model.apply(frame, silhouette);
  EXPECT_EQ(cv::countNonZero(silhouette(cv::Rect(60, 65, 24, 40))), 0);  // inside the NaN block, off its edge
  EXPECT_EQ(cv::countNonZero(silhouette(cv::Rect(0, 0, 40, 120))), 0);
  EXPECT_EQ(cv::countNonZero(silhouette(cv::Rect(120, 0, 40, 120))), 0);
  EXPECT_GT(cv::countNonZero(silhouette(cv::Rect(60, 40, 24, 15))), 300);  // the valid part still is
}

TEST(DepthSilhouette, HolesWhileLearningDoNotBecomeForegroundLater)
{
  DepthSilhouetteParams p = quickParams();
  p.unknown_is_foreground = false;
  DepthSilhouette model(p);
  cv::Mat silhouette;
  for (int i = 0; i < p.init_frames; ++i)
  {
    cv::Mat f = wallFrame(4.0, i);
    f(cv::Rect(100, 20, 30, 30)).setTo(0.0f);  // a surface that never returns
    model.apply(f, silhouette);
  }
  model.apply(wallFrame(4.0, 77), silhouette);
  EXPECT_EQ(cv::countNonZero(silhouette), 0);
}

TEST(DepthSilhouette, MarginGrowsWithDepth)
{
  DepthSilhouetteParams p = quickParams();
  DepthSilhouette near_model(p), far_model(p);
  learnWall(near_model, 1.5);
  learnWall(far_model, 6.0);
  const cv::Mat truth = personMask(60);
  cv::Mat near_sil, far_sil, far_sil2;
  // 0.15 m in front: well above the margin at 1.35 m (0.061 m), below it at 5.85 m (0.255 m).
  near_model.apply(withPerson(wallFrame(1.5, 50), truth, 1.35), near_sil);
  far_model.apply(withPerson(wallFrame(6.0, 50), truth, 5.85), far_sil);
  EXPECT_GT(iou(near_sil, truth), 0.95);
  EXPECT_EQ(cv::countNonZero(far_sil), 0);
  // 0.5 m in front at 5.5 m is above the margin (0.23 m).
  far_model.apply(withPerson(wallFrame(6.0, 51), truth, 5.5), far_sil2);
  EXPECT_GT(iou(far_sil2, truth), 0.95);
}

TEST(DepthSilhouette, BothEncodingsGiveTheSameMask)
{
  DepthSilhouette metres(quickParams()), millimetres(quickParams());
  cv::Mat sm, smm;
  for (int i = 0; i < 15; ++i)
  {
    cv::Mat f = wallFrame(3.0, i);
    if (i >= 10)
      f = withPerson(f, personMask(20 + 5 * i), 2.0);
    f(cv::Rect(0, 0, 10, 10)).setTo(0.0f);
    // Millimetre steps in both: the float image carries what the 16-bit one can say.
    cv::Mat mm = toMillimetres(f), m;
    mm.convertTo(m, CV_32FC1, 0.001);
    metres.apply(m, sm);
    millimetres.apply(mm, smm);
    ASSERT_EQ(cv::countNonZero(sm != smm), 0) << "frame " << i;
  }
  EXPECT_GT(cv::countNonZero(sm), 1000);
}

TEST(DepthSilhouette, PersonPresentFromFrameZeroIsNotLearnt)
{
  DepthSilhouetteParams p = quickParams();
  p.init_frames = 20;
  DepthSilhouette model(p);
  cv::Mat silhouette;
  // Walks 4 px a frame from x = 10: any one pixel is covered in at most 7 of the 20 samples.
  for (int i = 0; i < p.init_frames; ++i)
    model.apply(withPerson(wallFrame(4.0, i), personMask(10 + 4 * i), 2.5), silhouette);
  ASSERT_TRUE(model.initialised());
  EXPECT_NEAR(model.background().at<float>(70, 20), 4.0, 0.05);  // where it stood at frame 0
  const cv::Mat truth = personMask(10);
  model.apply(withPerson(wallFrame(4.0, 123), truth, 2.5), silhouette);
  EXPECT_GT(iou(silhouette, truth), 0.95);
}

TEST(DepthSilhouette, OutsideTheRangeIsNeverForeground)
{
  DepthSilhouetteParams p = quickParams();
  p.min_range = 1.0;
  DepthSilhouette model(p);
  learnWall(model, 4.0);
  cv::Mat silhouette;
  model.apply(withPerson(wallFrame(4.0, 99), personMask(60), 0.6), silhouette);
  EXPECT_EQ(cv::countNonZero(silhouette), 0);
}

TEST(DepthSilhouette, IsolatedSpeckleIsRemoved)
{
  DepthSilhouette model(quickParams());
  learnWall(model, 4.0);
  cv::Mat frame = wallFrame(4.0, 99);
  for (int i = 0; i < 30; ++i)
    frame.at<float>(5 + 3 * i, 7 + 5 * i) = 1.0f;  // single flying pixels
  cv::Mat silhouette;
  model.apply(frame, silhouette);
  EXPECT_EQ(cv::countNonZero(silhouette), 0);
}

TEST(DepthSilhouette, BackgroundRevealedAfterAPersonLeftIsLearntAtOnce)
{
  DepthSilhouetteParams p = quickParams();
  DepthSilhouette model(p);
  cv::Mat silhouette;
  const cv::Mat still = personMask(60);
  for (int i = 0; i < p.init_frames; ++i)  // stands still through the whole learning: learnt in
    model.apply(withPerson(wallFrame(4.0, i), still, 2.5), silhouette);
  model.apply(wallFrame(4.0, 200), silhouette);  // gone: the wall behind is the background now
  cv::Mat truth = still;
  model.apply(withPerson(wallFrame(4.0, 201), truth, 2.5), silhouette);
  EXPECT_GT(iou(silhouette, truth), 0.95);
}

TEST(DepthSilhouette, RejectsBadParametersAndImages)
{
  DepthSilhouetteParams p;
  p.max_range = p.min_range;
  EXPECT_THROW(DepthSilhouette{p}, std::invalid_argument);
  DepthSilhouette model;
  EXPECT_FALSE(model.setParams(p).empty());
  cv::Mat silhouette;
  EXPECT_THROW(model.apply(cv::Mat(), silhouette), std::invalid_argument);
  EXPECT_THROW(model.apply(cv::Mat(kSize, CV_8UC1, cv::Scalar(3)), silhouette), std::invalid_argument);
}

TEST(Deprojection, PrincipalPointLiesOnTheOpticalAxisAndOffsetsScaleWithDepth)
{
  const PinholeIntrinsics k{525.0, 525.0, 319.5, 239.5};
  const cv::Point3d axis = deprojectPixel({319.5, 239.5}, 3.0, k);
  EXPECT_DOUBLE_EQ(axis.x, 0.0);
  EXPECT_DOUBLE_EQ(axis.y, 0.0);
  EXPECT_DOUBLE_EQ(axis.z, 3.0);
  const cv::Point3d p = deprojectPixel({319.5 + 105.0, 239.5 - 52.5}, 2.0, k);
  EXPECT_NEAR(p.x, 0.4, 1e-12);
  EXPECT_NEAR(p.y, -0.2, 1e-12);
}

TEST(MedianDepth, IgnoresHolesAndAMinorityOfBackgroundPixels)
{
  cv::Mat depth(kSize, CV_32FC1, cv::Scalar(5.0));
  const cv::Mat mask = personMask(60);
  depth.setTo(cv::Scalar(2.0), mask);
  depth(cv::Rect(60, 40, 24, 20)).setTo(0.0f);                       // holes
  depth(cv::Rect(60, 60, 3, 50)).setTo(5.0f);                        // edge pixels that see the wall
  EXPECT_NEAR(medianDepth(depth, mask, cv::Rect(0, 0, 160, 120)), 2.0, 1e-6);
  EXPECT_NEAR(medianDepth(toMillimetres(depth), mask, cv::Rect(50, 20, 1000, 1000)), 2.0, 1e-6);
  EXPECT_EQ(medianDepth(depth, cv::Mat::zeros(kSize, CV_8UC1), cv::Rect(0, 0, 160, 120)), 0.0);
}

}  // namespace
}  // namespace torso_tracker

namespace torso_tracker
{
namespace
{
TEST(TorsoPosition, CentreIsTheTorsoPixelsMeanColumnAtTheSegmentsDepthPlusTheOffset)
{
  const PinholeIntrinsics k{200.0, 200.0, 159.5, 119.5};
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(6000));
  const cv::Rect box(139, 79, 41, 61);  // centre (159.5, 109.5)
  depth(box).setTo(cv::Scalar(3000));
  depth(cv::Rect(139, 79, 41, 10)).setTo(cv::Scalar(0));  // holes: ignored
  cv::Mat silhouette = cv::Mat::zeros(depth.size(), CV_8UC1);
  silhouette(box).setTo(255);
  const std::vector<cv::Point2f> polygon{{139, 79}, {180, 79}, {180, 140}, {139, 140}};
  const TorsoPosition p = torsoPosition(depth, silhouette, polygon, box, k, TorsoPositionParams{0.1, 0.5, 0.0, 0.5});
  ASSERT_TRUE(p.valid);
  EXPECT_NEAR(p.centre.z, 3.1, 1e-6);
  EXPECT_NEAR(p.centre.x, 0.0, 1e-9);
  EXPECT_NEAR(p.centre.y, -10.0 * 3.1 / 200.0, 1e-6);  // centroid_weight 0: the box row alone
  EXPECT_NEAR(p.width, 41 * 3.1 / 200.0, 1e-6);
  // centroid_weight 1: the mean row of the valid pixels (rows 89..139), below the box row.
  const TorsoPosition q = torsoPosition(depth, silhouette, polygon, box, k, TorsoPositionParams{0.1, 0.5, 1.0, 0.5});
  ASSERT_TRUE(q.valid);
  EXPECT_NEAR(q.centre.y, (114.5 - 119.5) * 3.1 / 200.0, 1e-6);
}

TEST(TorsoPosition, AnArmHeldInFrontDoesNotTakeTheTorsosDepth)
{
  const PinholeIntrinsics k{200.0, 200.0, 159.5, 119.5};
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(6000));
  const cv::Rect box(139, 79, 40, 60);
  depth(box).setTo(cv::Scalar(3000));
  depth(cv::Rect(139, 99, 40, 18)).setTo(cv::Scalar(2400));  // a forearm across the torso: 30 % of it, 0.6 m nearer
  const std::vector<cv::Point2f> polygon{{139, 79}, {179, 79}, {179, 139}, {139, 139}};
  TorsoPositionParams params;
  params.surface_to_centre = 0.1;
  const TorsoPosition densest = torsoPosition(depth, cv::Mat(), polygon, box, k, params);
  ASSERT_TRUE(densest.valid);
  EXPECT_NEAR(densest.centre.z, 3.1, 1e-6);
  params.cluster_width = 0.0;  // the front cluster: the arm (>= 20 % of the samples, the torso beyond depth_band)
  const TorsoPosition front = torsoPosition(depth, cv::Mat(), polygon, box, k, params);
  ASSERT_TRUE(front.valid);
  EXPECT_NEAR(front.centre.z, 2.5, 1e-6);
}

TEST(DensestDepth, MedianOfTheFullestWindowAndZeroWithoutSamples)
{
  std::vector<float> none;
  EXPECT_EQ(densestDepth(none, 0.15), 0.0);
  std::vector<float> v{1.0f, 1.05f, 2.0f, 2.02f, 2.04f, 2.06f, 6.5f, 6.6f};
  EXPECT_FLOAT_EQ(static_cast<float>(densestDepth(v, 0.15)), 2.04f);  // window 2.0..2.06: 4 samples
}

TEST(TorsoPosition, BackgroundSeenInTheBoxIsRejectedWithoutASilhouette)
{
  const PinholeIntrinsics k{200.0, 200.0, 159.5, 119.5};
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(6.0f));
  const cv::Rect box(100, 80, 100, 60);
  depth(cv::Rect(100, 80, 40, 60)).setTo(cv::Scalar(3.0f));  // the torso fills 40 % of the box, the wall the rest
  const TorsoPosition p = torsoPosition(depth, cv::Mat(), {}, box, k, TorsoPositionParams{0.0, 0.5, 0.0, 0.5});
  ASSERT_TRUE(p.valid);
  EXPECT_NEAR(p.centre.z, 3.0, 1e-6);                        // the median of the box would be the wall
  EXPECT_NEAR(p.centre.x, (120.0 - 159.5) * 3.0 / 200.0, 1e-9);  // the torso's columns, not the box's
}

TEST(TorsoPosition, InvalidWithoutValidDepthOrWithDegenerateIntrinsics)
{
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.0f));
  const cv::Rect box(100, 100, 20, 20);
  EXPECT_FALSE(torsoPosition(depth, cv::Mat(), {}, box, PinholeIntrinsics{200, 200, 160, 120}).valid);
  depth.setTo(2.0f);
  EXPECT_TRUE(torsoPosition(depth, cv::Mat(), {}, box, PinholeIntrinsics{200, 200, 160, 120}).valid);
  EXPECT_FALSE(torsoPosition(depth, cv::Mat(), {}, box, PinholeIntrinsics{0, 200, 160, 120}).valid);
}
}  // namespace
}  // namespace torso_tracker

namespace torso_tracker
{
namespace
{
TEST(TorsoPosition, CentreRowMovesTheDeprojectedPointDownTheBox)
{
  const PinholeIntrinsics k{200.0, 200.0, 159.5, 119.5};
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(2.0f));
  const cv::Rect box(140, 80, 40, 100);
  const TorsoPosition top = torsoPosition(depth, cv::Mat(), {}, box, k, TorsoPositionParams{0.0, 0.0, 0.0, 0.5});
  const TorsoPosition low = torsoPosition(depth, cv::Mat(), {}, box, k, TorsoPositionParams{0.0, 1.0, 0.0, 0.5});
  ASSERT_TRUE(top.valid && low.valid);
  EXPECT_NEAR(low.centre.y - top.centre.y, 100 * 2.0 / 200.0, 1e-9);
}
}  // namespace
}  // namespace torso_tracker
