// Pre-processing and contour sampling.
#include "shapes.hpp"

#include <torso_tracker/contour_sampling.hpp>
#include <torso_tracker/preprocessing.hpp>

#include <gtest/gtest.h>

using namespace torso_tracker;

TEST(Preprocessing, ClosingFillsHolesAndTheLargestComponentIsTheFigure)
{
  cv::Mat m = test::stickFigure();
  cv::circle(m, {160, 110}, 6, 0, cv::FILLED);           // a hole in the torso
  cv::rectangle(m, cv::Rect(5, 5, 12, 12), 255, cv::FILLED);  // a small blob far away
  const PreprocessResult r = preprocess(m, PreprocessParams());
  ASSERT_TRUE(r.has_figure());
  // The hole is inside the outer contour (filled), the blob is outside it (dropped).
  EXPECT_GT(cv::pointPolygonTest(r.outer_contour, cv::Point2f(160, 110), false), 0);
  EXPECT_LT(cv::pointPolygonTest(r.outer_contour, cv::Point2f(10, 10), false), 0);
  PreprocessParams dog;
  dog.mode = PreprocessMode::ThesisDoG;
  const PreprocessResult d = preprocess(m, dog);
  ASSERT_FALSE(d.mask.empty());
  EXPECT_EQ(d.mask.at<uchar>(cv::Point(160, 110) - d.mask_roi.tl()), 255);  // hole filled in the mask too
  EXPECT_TRUE(cv::Rect(90, 30, 20, 15).contains(r.figure_box.tl())) << r.figure_box;
  EXPECT_GT(r.outer_contour.size(), 100u);
}

TEST(Preprocessing, ComponentsBelowTheMinimumAreaAreNoFigure)
{
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(m, cv::Rect(100, 100, 5, 5), 255, cv::FILLED);
  PreprocessParams p;
  p.min_figure_area = 60;
  EXPECT_FALSE(preprocess(m, p).has_figure());
  p.min_figure_area = 1;
  EXPECT_TRUE(preprocess(m, p).has_figure());
}

TEST(Preprocessing, ThresholdSeparatesFigureFromDimNoise)
{
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(m, cv::Rect(100, 60, 80, 120), 60, cv::FILLED);  // below t = 80: background
  PreprocessParams p;
  p.sigma = 0.0;
  EXPECT_FALSE(preprocess(m, p).has_figure());
  p.threshold = 40;
  EXPECT_TRUE(preprocess(m, p).has_figure());
}

TEST(Preprocessing, DifferenceOfGaussiansGivesAThinContourOnTheBoundary)
{
  PreprocessParams p;
  p.mode = PreprocessMode::ThesisDoG;
  const cv::Mat m = test::stickFigure();
  const PreprocessResult r = preprocess(m, p);
  ASSERT_FALSE(r.edge_points.empty());
  // Every edge pixel is within 1.5 px of the figure's boundary, and they are about as many as the
  // boundary pixels (a thin, 1-px contour).
  cv::Mat boundary = cv::Mat::zeros(m.size(), CV_8UC1);
  cv::drawContours(boundary, std::vector<std::vector<cv::Point>>{r.outer_contour}, 0, 255, 1);
  cv::Mat dist;
  cv::distanceTransform(255 - boundary, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  for (const auto& e : r.edge_points)
    EXPECT_LE(dist.at<float>(cvRound(e.y), cvRound(e.x)), 1.5f);
  EXPECT_LT(r.edge_points.size(), 1.6 * r.outer_contour.size());
}

TEST(ContourSampling, SamplesAreEvenlySpacedOnTheContour)
{
  const PreprocessResult r = preprocess(test::dumbbell(), PreprocessParams());
  SamplingParams s;
  s.spacing = 4.0;
  const auto loop = sampleContour(r.outer_contour, s);
  ASSERT_GT(loop.size(), 50u);
  for (size_t i = 0; i < loop.size(); ++i)
  {
    const double d = cv::norm(loop[(i + 1) % loop.size()] - loop[i]);
    EXPECT_GT(d, 2.0);
    EXPECT_LT(d, 5.0);
  }
}

TEST(ContourSampling, MaxSamplesBoundsTheCount)
{
  const PreprocessResult r = preprocess(test::stickFigure(), PreprocessParams());
  SamplingParams s;
  s.spacing = 1.0;
  s.max_samples = 100;
  EXPECT_EQ(sampleContour(r.outer_contour, s).size(), 100u);
}

TEST(ContourSampling, DegenerateChainsDoNotThrow)
{
  EXPECT_TRUE(sampleContour({}, SamplingParams()).empty());
  EXPECT_EQ(sampleContour({{3, 3}}, SamplingParams()).size(), 1u);
  EXPECT_NO_THROW(sampleContour({{3, 3}, {3, 3}, {3, 3}, {3, 3}}, SamplingParams()));
  EXPECT_NO_THROW(resampleLoop({{0, 0}, {1, 0}, {2, 0}}, 0.5, 10));
}
