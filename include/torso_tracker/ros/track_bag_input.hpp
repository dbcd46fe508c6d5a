// The inputs of track_bag: a bag topic, a folder of PNGs or a video, read frame by frame. Shared by track_bag
// and its fuzzers (fuzz/fuzz_track_bag_*.cpp), so that they test the code the tool runs.
#pragma once

#include <ros/time.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace torso_tracker
{
namespace track_bag
{

/// How a folder's or video's frames are stamped and converted.
struct InputOptions
{
  double fps = 30.0, start = 0.0;
  std::string frame_id = "camera";
  bool camera = false;  ///< camera images: a video keeps its colour
};

/// Largest stamp a folder's or video's frame may get (ros::Time holds 32-bit seconds).
constexpr double kMaxStamp = 4294967294.0;

// One frame from a source: an image, or why a file of a folder could not be read.
struct Frame
{
  sensor_msgs::ImageConstPtr image;
  ros::Time receive_time;
  std::string skipped;  ///< non-empty: this entry could not be read (image is null)
};

// A bag topic, a folder of PNGs or a video, read in order.
class Source
{
public:
  virtual ~Source() = default;
  /// false at the end.
  virtual bool next(Frame* frame) = 0;
  /// Frames expected, -1 when unknown.
  virtual int64_t total() const = 0;
  /// For the summary, e.g. "topic /silhouette".
  virtual std::string describe() const = 0;
  /// Back to the first frame (for a second pass after priming the background); false if that failed.
  virtual bool rewind() = 0;
  /// Passes over one frame; false at the end. A video only decodes it (no colour conversion).
  virtual bool skip()
  {
    Frame frame;
    return next(&frame);
  }
  /// The files read (a folder's PNGs), so that none of them is taken as the output.
  virtual std::vector<std::string> inputFiles() const { return {}; }
  /// Why there was no frame at all (a bag's topic without messages), or "".
  virtual std::string emptyError() const { return std::string(); }
};


/// Each opens its input and returns "" or the error (then *source may hold a half-opened source). Reading a
/// corrupted bag throws std::runtime_error from next(), naming the message.
std::string openBag(const std::string& path, const std::string& topic, std::unique_ptr<Source>* source);
std::string openFolder(const std::string& dir, const InputOptions& opt, std::unique_ptr<Source>* source);
std::string openVideo(const std::string& path, const InputOptions& opt, std::unique_ptr<Source>* source);

/// Why a bag file must not be handed to rosbag (a record whose lengths reach beyond the end of the file, a chunk
/// claiming more uncompressed bytes than it can hold: 512 MB, 4096:1, its own size when uncompressed; rosbag
/// allocates what they claim before reading), or "".
std::string bagStructureError(const std::string& path);

/// One PNG file as frame `header`: the image, or in frame->skipped why not (too large by its header: not
/// decoded; unreadable; an unsupported layout).
void readPng(const std::string& file, const std_msgs::Header& header, Frame* frame);

/// Width and height from a PNG's IHDR chunk; false if the file does not start like a PNG.
bool pngHeaderSize(const std::string& file, uint32_t* width, uint32_t* height);
/// Why a PNG must not be decoded (larger than the tracker's size limit by its header), or "".
std::string pngTooLarge(const std::string& file);

/// Stamp of frame i of a folder or video.
double frameStamp(const InputOptions& opt, uint64_t i);

bool fileReadable(const std::string& path);
std::string lower(std::string s);

}  // namespace track_bag
}  // namespace torso_tracker
