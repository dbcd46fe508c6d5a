// libFuzzer harness: random bytes as a track_bag --depth-topic input bag (src/ros/track_bag/depth_input.cpp and
// bag_source.cpp): DepthInput::load reads the camera_info topic and returns "" with at least one CameraInfo, or
// an error that is one of track_bag's messages (it never throws); then the depth topic is read as
// openBagSource + next (a corrupted message is a std::runtime_error naming it) and each depth image goes
// through DepthInput::apply (a depth image or the reason it is dropped). Anything else escapes and is a crash.
#include "track_bag_input_fuzz.hpp"

#include "../src/ros/track_bag/depth_input.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string path = fuzz::writeInput(data, size, ".bag");
  torso_tracker::track_bag::DepthInput depth;
  std::string error;
  try
  {
    error = depth.load(path, "/camera/depth/camera_info");
  }
  catch (const std::exception&)
  {
    std::abort();  // load reports, it does not throw
  }
  if (error.empty() == depth.infos.empty())
    std::abort();  // infos without an error, or an error with infos
  if (!error.empty())
    return 0;  // track_bag prints it and exits 1
  for (const auto& info : depth.infos)
    depth.nearest(info->header.stamp);
  fuzz::readBagFrames(path, "/camera/depth/image_raw", 16, [&depth](const torso_tracker::track_bag::Frame& frame) {
    cv::Mat depth_image;
    sensor_msgs::Image silhouette;
    const std::string dropped = depth.apply(frame.image, &depth_image, &silhouette);
    if (dropped.empty() && (depth_image.empty() || silhouette.data.size() != depth_image.total()))
      std::abort();
  });
  return 0;
}
