// libFuzzer harness: random masks through the whole pipeline (several frames, so the tracker runs too).
// Input: 2 bytes width, 2 bytes height (each mod 400 + 1), one byte of parameters, then pixels
// (repeated to fill the frame; non-zero = figure).
#include <torso_tracker/debug_drawing.hpp>
#include <torso_tracker/pipeline.hpp>

#include <cstdint>
#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  if (size < 6)
    return 0;
  const int w = (data[0] | (data[1] << 8)) % 400 + 1;
  const int h = (data[2] | (data[3] << 8)) % 400 + 1;
  const uint8_t flags = data[4];
  data += 5;
  size -= 5;
  torso_tracker::PipelineParams p;
  p.preprocess.mode = (flags & 1) ? torso_tracker::PreprocessMode::ThesisDoG : torso_tracker::PreprocessMode::Contour;
  p.preprocess.sigma = (flags >> 1) & 3;
  p.preprocess.min_figure_area = (flags & 8) ? 1.0 : 60.0;
  p.sampling.spacing = 1.0 + ((flags >> 4) & 7);
  p.segmentation.merge_rule = (flags & 128) ? torso_tracker::MergeRule::Persistence : torso_tracker::MergeRule::BallDistance;
  torso_tracker::Pipeline pipeline(p);
  cv::Mat m(h, w, CV_8UC1);
  for (int frame = 0; frame < 3; ++frame)
  {
    for (int i = 0; i < w * h; ++i)
      m.data[i] = data[(i + frame * 7) % size];
    const torso_tracker::FrameResult r = pipeline.process(m, frame * 0.033);
    if (!r.ok)
      std::abort();  // a valid CV_8UC1 frame within the size limit must always be processed
    if (r.torso.valid && !(r.torso.confidence >= 0.f && r.torso.confidence <= 1.f))
      std::abort();
    (void)torso_tracker::drawDebugImage(m, r);
  }
  return 0;
}
