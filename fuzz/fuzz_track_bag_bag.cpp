// libFuzzer harness: random bytes as a track_bag input bag (src/ros/track_bag/bag_source.cpp openBagSource): open refuses it with a
// message (or a std::exception, which track_bag's main reports, exit 1), or every message read is consistent
// (track_bag_input_fuzz.hpp); a corrupted message is a std::runtime_error naming it (exit 1). Anything else
// escapes and is a crash.
#include "track_bag_input_fuzz.hpp"

#include <memory>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string path = fuzz::writeInput(data, size, ".bag");
  std::unique_ptr<torso_tracker::track_bag::Source> source;
  try
  {
    std::string error;
    source = torso_tracker::track_bag::openBagSource(path, "/silhouette", &error);
    if (!error.empty())
      return 0;
  }
  catch (const std::exception&)
  {
    return 0;
  }
  torso_tracker::track_bag::Frame frame;
  try
  {
    for (int i = 0; i < 64 && source->next(&frame); ++i)
      fuzz::checkFrame(frame, true);
  }
  catch (const std::runtime_error& e)
  {
    if (std::string(e.what()).find("cannot read message ") != 0)
      std::abort();  // not the message track_bag prints
  }
  return 0;
}
