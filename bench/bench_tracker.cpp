// Per-frame cost of the tracking step (TorsoTracker::update: area confidence, model update, distance map,
// translation search, regression) on a synthetic stick figure moving at 2 px/frame, at 320x240 and
// 640x480 scale. Run with --benchmark_repetitions=10 for the median.
#include <torso_tracker/torso_tracking.hpp>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include <vector>

using namespace torso_tracker;

namespace
{
// The figure of test_tracker_sequences.cpp at 320x240, scaled by `s`: torso 40x60, head, arms, legs.
struct Figure
{
  std::vector<cv::Point2f> outline;  // in torso coordinates
  std::vector<cv::Rect> parts;       // torso first
};

Figure makeFigure(int s)
{
  const std::vector<cv::Rect> rects{{0, 0, 40, 60},  {10, -20, 20, 20}, {-18, 0, 18, 8},  {-18, 0, 10, 50},
                                    {40, 0, 18, 8},  {48, 0, 10, 50},   {2, 60, 14, 60}, {24, 60, 14, 60}};
  Figure f;
  const cv::Point o(40 * s, 40 * s);
  cv::Mat mask(200 * s, 160 * s, CV_8UC1, cv::Scalar(0));
  for (const cv::Rect& r : rects)
  {
    const cv::Rect sr(r.x * s, r.y * s, r.width * s, r.height * s);
    f.parts.push_back(sr);
    cv::rectangle(mask, sr + o, cv::Scalar(255), cv::FILLED);
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (size_t i = 0; i < contours[0].size(); i += 3)  // ~3 px sample spacing, as the sampler's default
    f.outline.emplace_back(static_cast<float>(contours[0][i].x - o.x), static_cast<float>(contours[0][i].y - o.y));
  return f;
}

Segmentation frameAt(const Figure& f, cv::Point2f at)
{
  Segmentation seg;
  std::vector<cv::Point2f> outline;
  for (const auto& p : f.outline)
    outline.push_back(p + at);
  seg.contours = {outline};
  for (const cv::Rect& r : f.parts)
  {
    Segment s;
    s.area = r.area();
    s.box = cv::Rect2f(r.x + at.x, r.y + at.y, r.width - 1.f, r.height - 1.f);
    seg.segments.push_back(s);
  }
  std::stable_sort(seg.segments.begin(), seg.segments.end(),
                   [](const Segment& a, const Segment& b) { return a.area > b.area; });
  seg.figure_box = cv::boundingRect(outline);
  return seg;
}

void BM_TrackerUpdate(benchmark::State& state)
{
  const int scale = static_cast<int>(state.range(0));  // 1: 320x240, 2: 640x480
  const Figure f = makeFigure(scale);
  // 40 frames back and forth across the image: the figure keeps moving, the search never trivially idles.
  std::vector<Segmentation> frames;
  for (int i = 0; i < 40; ++i)
  {
    const float x = static_cast<float>(i < 20 ? 2 * i : 80 - 2 * i) * scale;
    frames.push_back(frameAt(f, cv::Point2f(100.f * scale + x, 60.f * scale)));
  }
  TorsoTracker tracker;
  double t = 0.0;
  size_t i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(tracker.update(frames[i], t));
    i = (i + 1) % frames.size();
    t += 1.0 / 30.0;
  }
  state.SetLabel(scale == 1 ? "320x240" : "640x480");
}
BENCHMARK(BM_TrackerUpdate)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// Matching alone: distance map of the current contour and the translation search.
void BM_DistanceMapAndSearch(benchmark::State& state)
{
  const int scale = static_cast<int>(state.range(0));
  const Figure f = makeFigure(scale);
  const cv::Point2f at(100.f * scale, 60.f * scale);
  const Segmentation prev = frameAt(f, at), cur = frameAt(f, at + cv::Point2f(2.f * scale, 0.f));
  const cv::Rect2f torso = prev.segments[0].box;
  const std::vector<cv::Point2f> model = verticesInBox(prev.contours, torso);
  const int r = 12;
  cv::Rect roi = cv::boundingRect(model);
  roi = cv::Rect(roi.x - r - 6, roi.y - r - 6, roi.width + 2 * r + 12, roi.height + 2 * r + 12);
  DistanceMap map;
  for (auto _ : state)
  {
    map.build(cur.contours, roi);
    benchmark::DoNotOptimize(searchTranslation(map, model, {0, 0}, r, 0.8, 1.0));
  }
}
BENCHMARK(BM_DistanceMapAndSearch)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
}  // namespace

BENCHMARK_MAIN();
