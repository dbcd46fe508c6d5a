// Work that follows the figure's shape, not its pixels: sampling and matching of a figure above the sampling's
// reference height (sample_reference_height) cost what the figure at that height costs.
#include <torso_tracker/pipeline.hpp>

#include "shapes.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

using namespace torso_tracker;

namespace
{
// The 320x240 stick figure (186 px tall) drawn at k times its size, `dx` px right at the 320x240 scale.
cv::Mat scaledFigure(int k, int dx = 0)
{
  cv::Mat m = cv::Mat::zeros(240 * k, 320 * k, CV_8UC1);
  const auto P = [&](int x, int y) { return cv::Point((x + dx) * k, y * k); };
  cv::ellipse(m, P(160, 110), cv::Size(28 * k, 45 * k), 0, 0, 360, 255, cv::FILLED);
  cv::circle(m, P(160, 50), 14 * k, 255, cv::FILLED);
  cv::line(m, P(160, 60), P(160, 70), 255, 10 * k);
  cv::line(m, P(138, 80), P(100, 120), 255, 11 * k);
  cv::line(m, P(182, 80), P(220, 120), 255, 11 * k);
  cv::line(m, P(148, 145), P(130, 215), 255, 15 * k);
  cv::line(m, P(172, 145), P(190, 215), 255, 15 * k);
  return m;
}

std::vector<cv::Point> outerContour(const cv::Mat& m)
{
  std::vector<std::vector<cv::Point>> c;
  cv::findContours(m.clone(), c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  return c.at(0);
}
}  // namespace

TEST(FigureScale, SpacingIsSampleSpacingUpToTheReferenceHeightAndGrowsWithTheFigureAbove)
{
  SamplingParams p;
  p.spacing = 3.0;
  p.reference_height = 240.0;
  EXPECT_EQ(figureSpacing(p, 100.0), 3.0);
  EXPECT_EQ(figureSpacing(p, 240.0), 3.0);
  EXPECT_DOUBLE_EQ(figureSpacing(p, 480.0), 6.0);
  p.reference_height = 0.0;  // off
  EXPECT_EQ(figureSpacing(p, 4800.0), 3.0);
}

TEST(FigureScale, FigureBelowTheReferenceHeightGetsTheSamplesOfAFixedSpacing)
{
  const std::vector<cv::Point> contour = outerContour(test::stickFigure());
  SamplingParams scaled, fixed;
  fixed.reference_height = 0.0;
  EXPECT_EQ(sampleContour(contour, scaled), sampleContour(contour, fixed)) << "native-scale outputs unchanged";
}

TEST(FigureScale, SampleCountOfAFigureAboveTheReferenceHeightDoesNotGrowWithItsResolution)
{
  SamplingParams p;
  const size_t at2 = sampleContour(outerContour(scaledFigure(2)), p).size();
  const size_t at4 = sampleContour(outerContour(scaledFigure(4)), p).size();
  const size_t at8 = sampleContour(outerContour(scaledFigure(8)), p).size();
  EXPECT_NEAR(static_cast<double>(at4), static_cast<double>(at2), 0.03 * at2);
  EXPECT_NEAR(static_cast<double>(at8), static_cast<double>(at2), 0.03 * at2);
  p.reference_height = 0.0;
  EXPECT_GT(sampleContour(outerContour(scaledFigure(4)), p).size(), 1.8 * at2) << "fixed spacing: grows";
}

TEST(FigureScale, FigureFourTimesTheSizeIsMatchedOnTheCoarseGrid_ItsShiftInImagePixels)
{
  // Moving 3 px a frame at 320x240 scale, i.e. 12 px at 4x: the 12-px search radius would not reach
  // the motion's change in image px without the coarse grid's scale, and the map would be 16x larger.
  Pipeline pipeline;
  FrameResult r;
  for (int i = 0; i < 8; ++i)
  {
    r = pipeline.process(scaledFigure(4, 3 * i), i / 30.0);
    ASSERT_TRUE(r.ok) << r.error;
  }
  ASSERT_TRUE(r.torso.valid);
  EXPECT_GT(r.segmentation.sample_scale, 2.5);
  EXPECT_GE(r.torso.match_distance, 0.0) << "a good match (source " << r.torso.source << ")";
  EXPECT_LE(r.torso.match_distance, pipeline.params().tracker.accept_distance + 1.0);
  // The search window is in image pixels: wider than the model box by about 2 * radius * scale.
  EXPECT_GT(r.torso.search_window.width, r.torso.box.width + 2.0 * 12 * 2.5);
}
