#include "source.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace torso_tracker
{
namespace track_bag
{

// Stamp of frame i of a folder or video.
double frameStamp(const Options& opt, uint64_t i)
{
  return opt.start + static_cast<double>(i) / opt.fps;
}

// Header of frame i of a folder or video.
std_msgs::Header syntheticHeader(const Options& opt, uint64_t i, ros::Time* receive)
{
  std_msgs::Header h;
  h.seq = static_cast<uint32_t>(i);
  const double stamp = frameStamp(opt, i);
  if (!(stamp <= kMaxStamp))  // a video of unknown length (a known length is checked before the run)
    throw std::runtime_error("frame " + std::to_string(i) + " would get the stamp " + std::to_string(stamp) +
                             " s, beyond ROS time (--fps / --start)");
  h.stamp.fromSec(stamp);
  h.frame_id = opt.frame_id;
  // rosbag refuses a receive time of 0.
  *receive = std::max(h.stamp, ros::TIME_MIN);
  return h;
}

InputKind inputKind(const std::string& path)
{
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st))
    return endsWith(lower(path), ".bag") ? InputKind::Bag : InputKind::Missing;
  if (std::filesystem::is_directory(st))
    return InputKind::Folder;
  if (endsWith(lower(path), ".bag"))
    return InputKind::Bag;
  std::ifstream f(path, std::ios::binary);
  char magic[8] = {0};
  f.read(magic, sizeof magic);
  return std::string(magic, static_cast<size_t>(std::max<std::streamsize>(f.gcount(), 0))) == "#ROSBAG " ?
             InputKind::Bag :
             InputKind::Video;
}

// Opens IN as a bag, folder or video; returns the error or an empty string.
std::string openSource(const Options& opt, InputKind kind, std::unique_ptr<Source>* source)
{
  std::string error;
  if (kind == InputKind::Bag)
  {
    if (opt.fps_given || opt.start_given)
      std::cerr << "track_bag: warning: --fps and --start apply to folders and videos; a bag keeps its stamps"
                << std::endl;
    *source = openBagSource(opt.input, opt.topic, &error);
  }
  else if (kind == InputKind::Folder)
    *source = openFolderSource(opt, opt.input, &error);
  else
    *source = openVideoSource(opt, opt.input, &error);
  return error;
}

bool fileReadable(const std::string& path)
{
  std::ifstream f(path);
  return f.good();
}

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool endsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace track_bag
}  // namespace torso_tracker
