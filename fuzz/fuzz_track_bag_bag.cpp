// libFuzzer harness: random bytes as a track_bag input bag (src/ros/track_bag/bag_source.cpp openBagSource): open refuses it with a
// message (or a std::exception, which track_bag's main reports, exit 1), or every message read is consistent
// (track_bag_input_fuzz.hpp); a corrupted message is a std::runtime_error naming it (exit 1). Anything else
// escapes and is a crash.
#include "track_bag_input_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string path = fuzz::writeInput(data, size, ".bag");
  fuzz::readBagFrames(path, "/silhouette", 64,
                      [](const torso_tracker::track_bag::Frame& frame) { fuzz::checkFrame(frame, true); });
  return 0;
}
