// libFuzzer harness: random bytes as a PNG of a track_bag input folder (src/ros/track_bag/folder_source.cpp readPng): never a
// crash, a hang or a decode beyond the size limit; the frame is an image or a reason (track_bag_input_fuzz.hpp).
#include "track_bag_input_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string path = fuzz::writeInput(data, size, ".png");
  std_msgs::Header header;
  header.frame_id = "camera";
  torso_tracker::track_bag::Frame frame;
  torso_tracker::track_bag::readPng(path, header, &frame);
  fuzz::checkFrame(frame, false);
  return 0;
}
