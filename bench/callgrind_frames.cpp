// A fixed number of frames through Pipeline::process, for instruction counts that do not depend on the load
// (Google Benchmark picks its iteration count by time). One thread, as bench_pipeline.
//   callgrind_frames SIZE [N]      SIZE 0..3 = 160x120 .. 1280x960, the benchmark's stick figure
//   callgrind_frames DIR/ [N]      DIR/0000.png ... (grey silhouettes)
//   callgrind_frames peopleK [N]   BM_SeveralPeople's 640x480 frame of eight figures, max_figures K (1..8)
//   valgrind --tool=callgrind --toggle-collect='torso_tracker::Pipeline::process*' callgrind_frames 1
//   callgrind_frames SIZE N debug  also draws the debug image of every frame (DebugDrawer, as the nodelet):
//   valgrind --tool=callgrind --toggle-collect='torso_tracker::DebugDrawer::draw*' callgrind_frames 1 128 debug
// Instructions per frame = callgrind's total / N. Prints a checksum of the results (same outputs, same sum).
#include <torso_tracker/debug_drawing.hpp>
#include <torso_tracker/pipeline.hpp>

#include "stick_figure.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace torso_tracker;

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: callgrind_frames SIZE(0..3)|DIR/ [N=128] [debug]\n");
    return 2;
  }
  const std::string what = argv[1];
  const int n = argc > 2 ? std::atoi(argv[2]) : 128;
  const bool debug = argc > 3 && std::string(argv[3]) == "debug";
  std::vector<cv::Mat> frames;
  PipelineParams params;
  if (what.rfind("people", 0) == 0)
  {
    frames.push_back(bench::severalPeople());
    params.figures.max_figures = std::max(1, std::atoi(what.c_str() + 6));
  }
  else if (!what.empty() && what.back() == '/')
  {
    char name[32];
    for (int i = 0; i < n; ++i)
    {
      std::snprintf(name, sizeof name, "%04d.png", i);
      frames.push_back(cv::imread(what + name, cv::IMREAD_GRAYSCALE));
      if (frames.back().empty())
      {
        std::fprintf(stderr, "cannot read %s%s\n", what.c_str(), name);
        return 1;
      }
    }
  }
  else
  {
    const cv::Size sizes[] = {{160, 120}, {320, 240}, {640, 480}, {1280, 960}};
    const cv::Size size = sizes[std::min(3, std::max(0, std::atoi(argv[1])))];
    for (int i = 0; i < 64; ++i)  // bench_pipeline's sequence: walking 1 px a frame, there and back
      frames.push_back(bench::stickFigure(size, (i < 32 ? i : 64 - i) - 16));
  }
  cv::setNumThreads(1);
  Pipeline pipeline(params);
  DebugDrawer drawer;
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const cv::Mat& frame = frames[static_cast<size_t>(i) % frames.size()];
    const FrameResult r = pipeline.process(frame, i / 30.0);
    sum += r.torso.box.x + r.torso.box.y + r.torso.box.width + static_cast<double>(r.segmentation.segments.size());
    if (debug)
      sum += cv::sum(drawer.draw(frame, r))[1] * 1e-6;
  }
  std::printf("%d frames, checksum %.6f\n", n, sum);
  return 0;
}
