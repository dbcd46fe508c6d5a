// The depth front end (DepthSilhouette::apply: classification against the learnt background, background
// update, opening and closing) per frame, after the background is learnt, single-threaded, at 320x240 and
// 640x480, 16UC1 (mm) and 32FC1 (m). Issue 18's target: <= 0.5 ms a frame at 640x480.
// Run: make bench-depth (prints Google Benchmark's table, then one line per 640x480 case against the target)
#include <torso_tracker/depth_silhouette.hpp>

#include "depth_frames.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

using namespace torso_tracker;

namespace
{
const cv::Size kSizes[] = {{320, 240}, {640, 480}};
constexpr double kTargetMs = 0.5;

void BM_DepthFrontEnd(benchmark::State& state)
{
  const cv::Size size = kSizes[state.range(0)];
  const std::vector<cv::Mat> frames = bench::depthFrames(size, 16, state.range(1) != 0);
  DepthSilhouette model;
  cv::Mat silhouette;
  for (size_t i = 0; !model.initialised(); ++i)
    model.apply(frames[i % frames.size()], silhouette);
  size_t i = 0;
  for (auto _ : state)
  {
    model.apply(frames[i++ % frames.size()], silhouette);
    benchmark::DoNotOptimize(silhouette.data);
  }
  state.SetItemsProcessed(state.iterations());
}

// The console table, and the median CPU time of each 640x480 case kept for the summary.
class SummaryReporter : public benchmark::ConsoleReporter
{
public:
  void ReportRuns(const std::vector<Run>& runs) override
  {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
      if (r.aggregate_name == "median" && r.benchmark_name().find("640x480:1/") != std::string::npos)
        medians.emplace_back(r.benchmark_name(), r.GetAdjustedCPUTime() / 1000.0);  // us -> ms
  }
  std::vector<std::pair<std::string, double>> medians;
};
}  // namespace

BENCHMARK(BM_DepthFrontEnd)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"size_320x240_640x480", "metres"})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

int main(int argc, char** argv)
{
  cv::setNumThreads(1);  // single-thread figures, as the target is stated
  benchmark::Initialize(&argc, argv);
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const auto& m : reporter.medians)
    std::printf("depth front end 640x480 %s: %.3f ms a frame CPU (median of 5; target <= %.1f ms): %s\n",
                m.first.find("metres:1") != std::string::npos ? "32FC1 m " : "16UC1 mm", m.second, kTargetMs,
                m.second <= kTargetMs ? "met" : "not met");
  return 0;
}
