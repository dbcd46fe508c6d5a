// Issue 19: one huge frame must not keep its work buffers for ever (the high-water mark is bounded).
#include <torso_tracker/matching.hpp>
#include <torso_tracker/pipeline.hpp>
#include <torso_tracker/preprocessing.hpp>
#include <torso_tracker/work_buffers.hpp>

#include "shapes.hpp"

#include <gtest/gtest.h>

namespace torso_tracker
{
namespace
{
constexpr std::size_t kMB = std::size_t(1) << 20;

cv::Mat hugeFigure(cv::Size size)
{
  cv::Mat m;
  cv::resize(test::stickFigure(), m, size, 0, 0, cv::INTER_NEAREST);
  return m;
}

TEST(BufferShrinkPolicy, KeepsSmallBuffersAndBuffersThatAreNeeded)
{
  BufferShrinkPolicy p;
  for (int i = 0; i < 1000; ++i)
    EXPECT_FALSE(p.release(BufferShrinkPolicy::kKeepBytes, 1));  // small: always kept
  for (int i = 0; i < 1000; ++i)
    EXPECT_FALSE(p.release(100 * kMB, 30 * kMB));  // a quarter or more of it is used
}

TEST(BufferShrinkPolicy, ReleasesAfterARunOfSmallFramesAndARunIsBrokenByALargeOne)
{
  BufferShrinkPolicy p;
  for (int i = 1; i < BufferShrinkPolicy::kSmallFrames; ++i)
    EXPECT_FALSE(p.release(100 * kMB, kMB));
  EXPECT_FALSE(p.release(100 * kMB, 50 * kMB));  // needed again: the run starts over
  for (int i = 1; i < BufferShrinkPolicy::kSmallFrames; ++i)
    EXPECT_FALSE(p.release(100 * kMB, kMB));
  EXPECT_TRUE(p.release(100 * kMB, kMB));
}

TEST(WorkBuffers, PreprocessingKeepsNothingOfAHugeFrame)
{
  const PreprocessParams params;
  preprocess(test::stickFigure(), params);
  const std::size_t steady = preprocessWorkBufferBytes();
  EXPECT_GT(steady, 0u);
  cv::Mat huge = cv::Mat::zeros(3000, 8000, CV_8UC1);  // a figure filling it: 2 x 24 MB of ROI buffers
  cv::ellipse(huge, {4000, 1500}, {3900, 1450}, 0, 0, 360, 255, cv::FILLED);
  preprocess(huge, params);
  EXPECT_LE(preprocessWorkBufferBytes(), BufferShrinkPolicy::kMaxKeptBytes);
  EXPECT_LE(preprocessWorkBufferBytes(), 2 * steady);
}

TEST(WorkBuffers, PreprocessingBuffersOfALargeFrameGoWithinAHundredNormalFrames)
{
  const PreprocessParams params;
  preprocess(test::stickFigure(), params);
  const std::size_t steady = preprocessWorkBufferBytes();
  cv::Mat large = cv::Mat::zeros(2000, 3000, CV_8UC1);  // a figure filling it: 2 x 6 MB, kept (below the cap)
  cv::ellipse(large, {1500, 1000}, {1450, 950}, 0, 0, 360, 255, cv::FILLED);
  preprocess(large, params);
  EXPECT_GT(preprocessWorkBufferBytes(), 10 * kMB);
  for (int i = 0; i < 100; ++i)
    preprocess(test::stickFigure(160 + i % 20), params);
  EXPECT_LE(preprocessWorkBufferBytes(), 2 * steady);
}

TEST(WorkBuffers, DistanceMapBuffersOfALargeRegionGoWithinAHundredNormalFrames)
{
  const std::vector<std::vector<cv::Point2f>> contour{{{10, 10}, {200, 10}, {200, 150}, {10, 150}}};
  DistanceMap map;
  map.build(contour, cv::Rect(0, 0, 320, 240));
  const std::size_t steady = map.bufferBytes();
  map.build(contour, cv::Rect(0, 0, 4000, 3000));  // 60 MB of edges and distances
  EXPECT_GT(map.bufferBytes(), 50 * kMB);
  for (int i = 0; i < 100; ++i)
    map.build(contour, cv::Rect(0, 0, 320, 240));
  EXPECT_LE(map.bufferBytes(), 2 * steady);
  EXPECT_FLOAT_EQ(map.at(10, 50), 0.f);  // still a distance map
}

TEST(WorkBuffers, PipelineAfterHugeFramesHoldsAtMostTwiceItsSteadyBuffers)
{
  Pipeline pipeline;
  double t = 0.0;
  for (int i = 0; i < 100; ++i)
    ASSERT_TRUE(pipeline.process(test::stickFigure(150 + i % 20), t += 0.04).ok);
  const std::size_t steady = preprocessWorkBufferBytes();
  EXPECT_TRUE(pipeline.process(hugeFigure({8000, 3000}), t += 0.04).ok);
  EXPECT_TRUE(pipeline.process(hugeFigure({3000, 8000}), t += 0.04).ok);
  for (int i = 0; i < 100; ++i)
    ASSERT_TRUE(pipeline.process(test::stickFigure(150 + i % 20), t += 0.04).ok);
  EXPECT_LE(preprocessWorkBufferBytes(), 2 * steady);
}
}  // namespace
}  // namespace torso_tracker
