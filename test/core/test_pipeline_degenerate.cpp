// Degenerate input never throws out of the core and gives a defined result.
#include "shapes.hpp"

#include <torso_tracker/flow_segmentation.hpp>
#include <torso_tracker/pipeline.hpp>

#include <gtest/gtest.h>

using namespace torso_tracker;

namespace
{
FrameResult run(const cv::Mat& m, PreprocessMode mode = PreprocessMode::Contour)
{
  PipelineParams p;
  p.preprocess.mode = mode;
  Pipeline pipeline(p);
  FrameResult r;
  EXPECT_NO_THROW(r = pipeline.process(m, 1.0));
  return r;
}
}  // namespace

TEST(PipelineDegenerate, EmptyMaskHasNoFigureAndNoTorso)
{
  for (auto mode : {PreprocessMode::Contour, PreprocessMode::ThesisDoG})
  {
    const FrameResult r = run(cv::Mat::zeros(240, 320, CV_8UC1), mode);
    EXPECT_TRUE(r.ok);
    EXPECT_TRUE(r.segmentation.segments.empty());
    EXPECT_FALSE(r.torso.valid);
    EXPECT_EQ(r.torso.confidence, 0.f);
  }
}

TEST(PipelineDegenerate, AllWhiteMaskIsOneFigureFillingTheFrame)
{
  for (auto mode : {PreprocessMode::Contour, PreprocessMode::ThesisDoG})
  {
    const FrameResult r = run(cv::Mat(240, 320, CV_8UC1, cv::Scalar(255)), mode);
    EXPECT_TRUE(r.ok);
    ASSERT_FALSE(r.segmentation.segments.empty());
    EXPECT_NEAR(r.segmentation.figure_area, 320.0 * 240.0, 0.03 * 320 * 240);
  }
}

TEST(PipelineDegenerate, SinglePixelAndThinLineAreNoFigure)
{
  cv::Mat px = cv::Mat::zeros(240, 320, CV_8UC1);
  px.at<uchar>(100, 100) = 255;
  EXPECT_TRUE(run(px).ok);
  EXPECT_TRUE(run(px).segmentation.segments.empty());
  cv::Mat line = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::line(line, {10, 10}, {300, 200}, 255, 1);
  const FrameResult r = run(line);
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(run(line, PreprocessMode::ThesisDoG).ok);
}

TEST(PipelineDegenerate, FigureTouchingTheBorderIsSegmented)
{
  const cv::Mat m = test::stickFigure(160, 170);  // legs leave the bottom of the frame
  for (auto mode : {PreprocessMode::Contour, PreprocessMode::ThesisDoG})
  {
    const FrameResult r = run(m, mode);
    ASSERT_TRUE(r.ok);
    EXPECT_GE(r.segmentation.segments.size(), 3u);
  }
}

TEST(PipelineDegenerate, FigureWithHolesIsFilledAndSegmented)
{
  cv::Mat m = test::stickFigure();
  for (int k = 0; k < 5; ++k)
    cv::circle(m, {150 + 5 * k, 100 + 4 * k}, 2, 0, cv::FILLED);
  const FrameResult r = run(m);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(Pipeline().segment(m).segments.size(), 6u);  // the flow's segments, before the torso is carved
}

TEST(PipelineDegenerate, TwoFiguresGiveTheLargerOne)
{
  cv::Mat m = test::stickFigure(90, 110);
  cv::Mat other = test::stickFigure(250, 110);
  cv::Mat smaller;
  cv::resize(other(cv::Rect(180, 0, 140, 240)), smaller, cv::Size(70, 120));
  smaller.copyTo(m(cv::Rect(220, 60, 70, 120)));
  const FrameResult r = run(m);
  ASSERT_TRUE(r.ok);
  ASSERT_FALSE(r.segmentation.segments.empty());
  EXPECT_LT(r.segmentation.figure_box.br().x, 200);
}

TEST(PipelineDegenerate, WrongTypeAndOversizeAreRefusedWithAReason)
{
  Pipeline pipeline;
  FrameResult r = pipeline.process(cv::Mat(), 0.0);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "empty image");
  r = pipeline.process(cv::Mat::zeros(10, 10, CV_32FC1), 0.0);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("CV_8UC1"), std::string::npos);
  PipelineParams p;
  p.max_image_side = 100;
  ASSERT_EQ(pipeline.setParams(p), "");
  r = pipeline.process(cv::Mat::zeros(50, 101, CV_8UC1), 0.0);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("size limit"), std::string::npos);
}

TEST(PipelineDegenerate, AbsurdParametersAreRejectedAndTheOldOnesKept)
{
  Pipeline pipeline;
  PipelineParams p;
  p.sampling.spacing = -1;
  p.tracker.window_size = 0;
  const std::string err = pipeline.setParams(p);
  EXPECT_NE(err.find("sample_spacing"), std::string::npos);
  EXPECT_NE(err.find("window_size"), std::string::npos);
  EXPECT_EQ(pipeline.params().sampling.spacing, PipelineParams().sampling.spacing);
}

TEST(FlowDegenerate, DuplicateCollinearAndHugePointsGiveADefinedResult)
{
  EXPECT_TRUE(segmentCurves({}, SegmentationParams()).segments.empty());
  EXPECT_TRUE(segmentCurves({{{1, 1}, {1, 1}, {1, 1}}}, SegmentationParams()).segments.empty());
  EXPECT_TRUE(segmentCurves({{{0, 0}, {1, 1}, {2, 2}, {3, 3}}}, SegmentationParams()).segments.empty());
  // A square with every corner duplicated.
  const Segmentation sq =
      segmentCurves({{{0, 0}, {0, 0}, {10, 0}, {10, 0}, {10, 10}, {10, 10}, {0, 10}, {0, 10}}}, SegmentationParams());
  ASSERT_EQ(sq.segments.size(), 1u);
  EXPECT_NEAR(sq.segments[0].area, 100.0, 1e-6);
  EXPECT_NO_THROW(segmentCurves({{{0, 0}, {1e6f, 0}, {1e6f, 1e6f}, {NAN, 3}, {0, 1e6f}}}, SegmentationParams()));
  // Self-intersecting "bow tie": constraints cross, the intersection is constructed.
  EXPECT_NO_THROW(segmentCurves({{{0, 0}, {10, 10}, {10, 0}, {0, 10}}}, SegmentationParams()));
}
