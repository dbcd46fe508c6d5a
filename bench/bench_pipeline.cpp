// Per-stage and end-to-end timings of the core, against the floor (one threshold + findContours pass).
// Run: make bench   (numbers printed, not asserted)
#include <torso_tracker/debug_drawing.hpp>
#include <torso_tracker/depth_silhouette.hpp>
#include <torso_tracker/pipeline.hpp>

#include "depth_frames.hpp"
#include "stick_figure.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include <vector>

using namespace torso_tracker;

namespace
{
const cv::Size kSizes[] = {{160, 120}, {320, 240}, {640, 480}, {1280, 960}};


// 64 frames of a figure walking 1 px a frame (scaled), so the tracker sees motion.
std::vector<cv::Mat> sequence(cv::Size size)
{
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 64; ++i)
    frames.push_back(bench::stickFigure(size, (i < 32 ? i : 64 - i) - 16));
  return frames;
}

void BM_Floor_ThresholdFindContours(benchmark::State& state)
{
  const auto frames = sequence(kSizes[state.range(0)]);
  cv::Mat bin;
  std::vector<std::vector<cv::Point>> contours;
  size_t i = 0;
  for (auto _ : state)
  {
    cv::threshold(frames[i++ % frames.size()], bin, 80, 255, cv::THRESH_BINARY);
    cv::findContours(bin, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    benchmark::DoNotOptimize(contours.data());
  }
}

void BM_Preprocess(benchmark::State& state)
{
  const auto frames = sequence(kSizes[state.range(0)]);
  PreprocessParams p;
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(preprocess(frames[i++ % frames.size()], p));
}

void BM_ContourSampling(benchmark::State& state)
{
  const PreprocessResult pre = preprocess(bench::stickFigure(kSizes[state.range(0)]), PreprocessParams());
  SamplingParams s;
  for (auto _ : state)
    benchmark::DoNotOptimize(sampleContour(pre.outer_contour, s));
}

void BM_TriangulationAndFlowSegmentation(benchmark::State& state)
{
  const PreprocessResult pre = preprocess(bench::stickFigure(kSizes[state.range(0)]), PreprocessParams());
  const auto loop = sampleContour(pre.outer_contour, SamplingParams());
  state.counters["samples"] = static_cast<double>(loop.size());
  for (auto _ : state)
    benchmark::DoNotOptimize(segmentCurves({loop}, SegmentationParams()));
}

void BM_PreprocessPlusSegmentation(benchmark::State& state)
{
  const auto frames = sequence(kSizes[state.range(0)]);
  Pipeline pipeline;
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(pipeline.segment(frames[i++ % frames.size()]));
}

void BM_TrackingUpdateAndMatching(benchmark::State& state)
{
  const auto frames = sequence(kSizes[state.range(0)]);
  Pipeline pipeline;
  std::vector<Segmentation> segs;
  for (const auto& f : frames)
    segs.push_back(pipeline.segment(f));
  TorsoTracker tracker;
  double t = 0.0;
  size_t i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(tracker.update(segs[i++ % segs.size()], t));
    t += 1.0 / 30.0;
  }
}

void BM_EndToEnd(benchmark::State& state)
{
  const auto frames = sequence(kSizes[state.range(0)]);
  // The figure's size, for the cost per 1,000 figure pixels (the scaling row of the table).
  state.counters["figure_px"] = cv::countNonZero(frames[0]);
  Pipeline pipeline;
  double t = 0.0;
  size_t i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(pipeline.process(frames[i++ % frames.size()], t));
    t += 1.0 / 30.0;
  }
}

// The results of a whole sequence, for the benchmarks of what follows the pipeline.
std::vector<FrameResult> processAll(Pipeline& pipeline, const std::vector<cv::Mat>& frames)
{
  std::vector<FrameResult> results;
  for (size_t i = 0; i < frames.size(); ++i)
    results.push_back(pipeline.process(frames[i], i / 30.0));
  return results;
}

// The calibrated confidence alone (issue 14): features of every figure and the logistic model, on the results of
// the end-to-end pipeline (part of BM_EndToEnd; here to show what it adds).
void BM_Confidence(benchmark::State& state)
{
  const auto frames = sequence(kSizes[state.range(0)]);
  Pipeline pipeline;
  std::vector<FrameResult> results = processAll(pipeline, frames);
  ConfidenceEstimator estimator;
  std::vector<ConfidenceFeatures> features;
  const PipelineParams& p = pipeline.params();
  size_t i = 0;
  for (auto _ : state)
  {
    FrameResult& r = results[i++ % results.size()];
    estimator.apply(r.figures, frames[0].size(), p.confidence_model, true, p.tracker, p.figures.confirm_frames,
                    &features);
    benchmark::DoNotOptimize(features.data());
  }
}

// Cost against the number of contour samples: the sample spacing (state.range(0) / 4 px) of the pipeline
// at 640x480 sets how many samples the triangulation and segmentation see.
void BM_SegmentVsSamples(benchmark::State& state)
{
  const auto frames = sequence(kSizes[2]);
  PipelineParams p;
  p.sampling.spacing = static_cast<double>(state.range(0)) / 4.0;
  Pipeline pipeline(p);
  PreprocessResult pre = preprocess(frames[0], p.preprocess);
  state.counters["samples"] = static_cast<double>(sampleContour(pre.outer_contour, p.sampling).size());
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(pipeline.segment(frames[i++ % frames.size()]));
}

// Several people (thesis 6.3.1): a 640x480 frame of 8 separate figures (4 x 2, each the 160x120 frame's
// figure); max_figures = state.range(0) of them are segmented and tracked. The cost per extra figure.
void BM_SeveralPeople(benchmark::State& state)
{
  const cv::Mat frame = bench::severalPeople();
  PipelineParams p;
  p.figures.max_figures = static_cast<int>(state.range(0));
  Pipeline pipeline(p);
  double t = 0.0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(pipeline.process(frame, t));
    t += 1.0 / 30.0;
  }
}

// The debug image of one tracked frame (what the nodelet draws while /debug_image is subscribed).
void BM_DebugImage(benchmark::State& state)
{
  const auto frames = sequence(kSizes[state.range(0)]);
  Pipeline pipeline;
  std::vector<FrameResult> results = processAll(pipeline, frames);
  DebugDrawer drawer;
  size_t i = 0;
  for (auto _ : state)
  {
    const size_t k = i++ % frames.size();
    benchmark::DoNotOptimize(drawer.draw(frames[k], results[k]).data);
  }
}

// The depth front end on 16UC1 depth (a wall at 4 m with noise and holes, the stick figure at 2.5 m), after
// the background is learnt: one frame per iteration.
void BM_DepthSilhouette(benchmark::State& state)
{
  const std::vector<cv::Mat> frames = bench::depthFrames(kSizes[state.range(0)]);
  DepthSilhouette model;
  cv::Mat silhouette;
  for (int i = 0; !model.initialised(); ++i)
    model.apply(frames[i % frames.size()], silhouette);
  size_t i = 0;
  for (auto _ : state)
  {
    model.apply(frames[i++ % frames.size()], silhouette);
    benchmark::DoNotOptimize(silhouette.data);
  }
}

void sizes(benchmark::internal::Benchmark* b)
{
  for (int i = 0; i < 4; ++i)
    b->Arg(i);
  b->ArgName("size_160x120_320x240_640x480_1280x960");
  b->Unit(benchmark::kMicrosecond);
  b->Repetitions(3)->ReportAggregatesOnly(true);
}
}  // namespace

BENCHMARK(BM_Floor_ThresholdFindContours)->Apply(sizes);
BENCHMARK(BM_Preprocess)->Apply(sizes);
BENCHMARK(BM_ContourSampling)->Apply(sizes);
BENCHMARK(BM_TriangulationAndFlowSegmentation)->Apply(sizes);
BENCHMARK(BM_PreprocessPlusSegmentation)->Apply(sizes);
BENCHMARK(BM_TrackingUpdateAndMatching)->Apply(sizes);
BENCHMARK(BM_EndToEnd)->Apply(sizes);
BENCHMARK(BM_Confidence)->Apply(sizes);
BENCHMARK(BM_DebugImage)->Apply(sizes);
BENCHMARK(BM_DepthSilhouette)->Apply(sizes);
BENCHMARK(BM_SeveralPeople)
    ->Arg(1)->Arg(2)->Arg(4)->Arg(8)
    ->ArgName("max_figures")
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_SegmentVsSamples)
    ->Arg(4)->Arg(6)->Arg(8)->Arg(12)->Arg(16)->Arg(24)->Arg(32)
    ->ArgName("spacing_x4")
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

int main(int argc, char** argv)
{
  cv::setNumThreads(1);  // single-thread figures, as the targets are stated
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
