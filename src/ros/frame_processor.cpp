#include <torso_tracker/ros/frame_processor.hpp>

#include <torso_tracker/debug_drawing.hpp>
#include <torso_tracker/ros/conversions.hpp>
#include <torso_tracker/work_buffers.hpp>

#include <malloc.h>

#include <algorithm>
#include <exception>

namespace torso_tracker
{
namespace
{
constexpr size_t kLargeFrameBytes = size_t(8) << 20;
}  // namespace

namespace
{
// Per figure its confidence features (setRecordFeatures, issue 14).
std::vector<ProcessedFrame::FigureFeatures> figureFeatures(const FrameResult& result)
{
  std::vector<ProcessedFrame::FigureFeatures> out;
  for (size_t i = 0; i < result.figures.size() && i < result.confidence_features.size(); ++i)
  {
    const FigureResult& f = result.figures[i];
    ProcessedFrame::FigureFeatures ff;
    ff.track_id = f.track_id;
    ff.primary = static_cast<int>(i) == result.primary;
    ff.confirmed = f.confirmed;
    ff.valid = f.torso.valid;
    ff.state = toString(f.state);
    ff.source = f.torso.source;
    ff.box = f.torso.box;
    ff.figure_box = f.figure_box;
    ff.confidence = f.torso.confidence;
    ff.area_confidence = f.torso.area_confidence;
    ff.x = result.confidence_features[i];
    out.push_back(std::move(ff));
  }
  return out;
}
}  // namespace

FrameProcessor::FrameProcessor(const PipelineParams& params) : pipeline_(params)
{
}

std::string FrameProcessor::setParams(const PipelineParams& params)
{
  return pipeline_.setParams(params);
}

void FrameProcessor::reset()
{
  pipeline_.reset();
  stamps_.forget();
}

// glibc keeps what a huge frame freed: freeing a block it had mmapped raises its mmap threshold to that block's
// size (up to 32 MB) and its trim threshold to twice that, so the next frames' blocks come from heaps that are
// never given back. Once the frame is gone (next frame), and again once the core has released its kept buffers
// (BufferShrinkPolicy), the free pages go back to the system.
void FrameProcessor::trimAfterLargeFrame(size_t image_bytes)
{
  if (frames_since_large_ >= 0)
    ++frames_since_large_;
  if (frames_since_large_ == 1 || frames_since_large_ == BufferShrinkPolicy::kSmallFrames + 2)
    malloc_trim(0);
  if (frames_since_large_ > BufferShrinkPolicy::kSmallFrames + 2)
    frames_since_large_ = -1;
  if (image_bytes > kLargeFrameBytes)
    frames_since_large_ = 0;
}

ProcessedFrame FrameProcessor::process(const sensor_msgs::Image& image, bool want_debug, const cv::Mat& colour)
{
  ProcessedFrame frame;
  ++counters_.in;
  trimAfterLargeFrame(image.data.size());
  try
  {
    cv::Mat mask;
    ImageLimits limits;  // the pipeline's own, which a caller may have set
    limits.max_side = pipeline_.params().max_image_side;
    limits.max_pixels = pipeline_.params().max_image_pixels;
    frame.error = imageToMask(image, &mask, limits);
    if (!frame.error.empty())
    {
      ++counters_.dropped;
      return frame;
    }
    // A looping bag or a restarted driver: the back window would mix two time lines.
    if (stamps_.wentBackwards(image.header.stamp))
    {
      pipeline_.reset();
      frame.time_reset = true;
    }

    const FrameResult result = pipeline_.process(mask, image.header.stamp.toSec(), colour);
    if (!result.ok)
    {
      frame.error = "refused by the pipeline: " + result.error;
      ++counters_.dropped;
      return frame;
    }
    frame.torso = toMsg(result, image.header, static_cast<int>(image.width), static_cast<int>(image.height));
    frame.torsos = toArrayMsg(result, image.header, static_cast<int>(image.width), static_cast<int>(image.height));
    if (record_features_)
      frame.features = figureFeatures(result);
    if (want_debug)
    {
      // A drawing failure must not cost the frame its TorsoStamped.
      try
      {
        frame.debug = debug_drawer_.draw(mask, result);
      }
      catch (const std::exception& e)
      {
        frame.debug_error = e.what();
      }
    }
    frame.ok = true;
    ++counters_.out;
    counters_.confidence_sum += frame.torso.confidence;
    if (frame.torso.box.width > 0)
      ++counters_.with_torso;
    for (const TrackedTorso& t : frame.torsos.torsos)
      counters_.tracks = std::max<uint64_t>(counters_.tracks, static_cast<uint64_t>(std::max(0, t.track_id)));
    return frame;
  }
  catch (const cv::Exception& e)
  {
    frame.error = std::string("OpenCV error: ") + e.what();
  }
  catch (const std::exception& e)
  {
    frame.error = std::string("error: ") + e.what();
  }
  catch (...)
  {
    frame.error = "unknown exception";
  }
  frame.ok = false;
  ++counters_.dropped;
  return frame;
}

}  // namespace torso_tracker
