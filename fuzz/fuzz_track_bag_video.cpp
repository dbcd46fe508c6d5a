// libFuzzer harness: random bytes as a track_bag input video (src/ros/track_bag/video_source.cpp openVideoSource, OpenCV's
// VideoCapture): open refuses it or every frame read (at most kFrames) is consistent (track_bag_input_fuzz.hpp);
// grey and --camera (colour) both; rewind works or says it failed.
#include "track_bag_input_fuzz.hpp"

#include <cstdlib>
#include <memory>

namespace
{
constexpr int kFrames = 8;

void readAll(const std::string& path, bool camera)
{
  torso_tracker::track_bag::Options opt;
  opt.camera = camera;
  std::unique_ptr<torso_tracker::track_bag::Source> source;
  std::string error;
  source = torso_tracker::track_bag::openVideoSource(opt, path, &error);
  if (!error.empty())
    return;
  torso_tracker::track_bag::Frame frame;
  for (int i = 0; i < kFrames && source->next(&frame); ++i)
    fuzz::checkFrame(frame, false);
  if (source->rewind())
    source->skip();
}
}  // namespace

// FFmpeg and OpenCV's own MJPEG reader (what decodes .avi/.mp4/.mkv here). The backends tried after them on a file
// they refuse are no file readers: GStreamer builds a pipeline per input (2-3 inputs/s), gphoto2 loads every
// camera driver (a 10 s timeout on the empty input), V4L2 and the image-sequence reader look for devices / names.
extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  for (const char* backend : {"GSTREAMER", "GPHOTO2", "V4L2", "IMAGES", "UEYE", "OBSENSOR", "INTEL_MFX"})
    setenv((std::string("OPENCV_VIDEOIO_PRIORITY_") + backend).c_str(), "0", 1);  // 0: disabled
  setenv("OPENCV_LOG_LEVEL", "ERROR", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string path = fuzz::writeInput(data, size, ".avi");
  readAll(path, false);
  readAll(path, true);
  return 0;
}
