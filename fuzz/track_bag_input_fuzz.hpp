// What every track_bag input harness checks of a frame read from a fuzzed file (fuzz_track_bag_*.cpp): a frame is
// an image or a reason it was skipped, never both nor neither; an image is consistent, within the size limit,
// and the tracker's conversion (imageToMask) refuses or converts it without throwing.
#pragma once

#include <torso_tracker/ros/image_input.hpp>
// track_bag's sources as the tool runs them (src/ros/track_bag/{bag,folder,video}_source.cpp).
#include "../src/ros/track_bag/source.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

namespace fuzz
{
// The input as a file on a RAM disk (the readers take paths); one per process, so parallel jobs do not share it.
inline std::string writeInput(const uint8_t* data, size_t size, const char* suffix)
{
  static const std::string base = "/dev/shm/torso_tracker_fuzz_" + std::to_string(::getpid());
  const std::string path = base + suffix;
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

inline void checkFrame(const torso_tracker::track_bag::Frame& frame, bool from_bag)
{
  if (static_cast<bool>(frame.image) == !frame.skipped.empty())
    std::abort();  // neither or both
  if (!frame.image)
    return;
  const sensor_msgs::Image& img = *frame.image;
  // A PNG or video frame is made by track_bag itself: consistent and within the limit. A bag's is as recorded.
  if (!from_bag && (img.width == 0 || img.height == 0 || img.width > 8192 || img.height > 8192 ||
                    static_cast<uint64_t>(img.step) * img.height != img.data.size()))
    std::abort();
  cv::Mat mask;
  const std::string error = torso_tracker::imageToMask(img, &mask);
  if (error.empty() && (mask.type() != CV_8UC1 || mask.cols != static_cast<int>(img.width) ||
                        mask.rows != static_cast<int>(img.height)))
    std::abort();
  if (!error.empty() && !mask.empty())
    std::abort();
}

// The first max_frames frames of `topic` in the bag at `path`, each given to on_frame, as track_bag reads them:
// a bag openBagSource refuses (a message, or a std::exception track_bag's main reports) ends it quietly; a corrupted
// message must be the std::runtime_error naming it (exit 1), any other escape aborts.
template <typename OnFrame>
void readBagFrames(const std::string& path, const std::string& topic, int max_frames, OnFrame on_frame)
{
  std::unique_ptr<torso_tracker::track_bag::Source> source;
  try
  {
    std::string error;
    source = torso_tracker::track_bag::openBagSource(path, topic, &error);
    if (!error.empty())
      return;
  }
  catch (const std::exception&)
  {
    return;
  }
  torso_tracker::track_bag::Frame frame;
  try
  {
    for (int i = 0; i < max_frames && source->next(&frame); ++i)
      on_frame(frame);
  }
  catch (const std::runtime_error& e)
  {
    if (std::string(e.what()).find("cannot read message ") != 0)
      std::abort();  // not the message track_bag prints
  }
}
}  // namespace fuzz
