// track_bag's inputs behind one interface: a bag topic (bag_source.cpp), a folder of PNGs (folder_source.cpp)
// or a video (video_source.cpp), read in order. The run sees only Source.
#pragma once

#include "options.hpp"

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
  /// Files the run reads besides the input path itself (a folder's PNGs), so --output cannot be one of them.
  virtual std::vector<std::string> inputFiles() const { return {}; }
  /// Why a run that read no frame failed, if the source can say better than "no frame could be read".
  virtual std::string emptyError() const { return std::string(); }
  /// Passes over one frame; false at the end. A video only decodes it (no colour conversion).
  virtual bool skip()
  {
    Frame frame;
    return next(&frame);
  }
};

// Largest stamp a folder's or video's frame may get (ros::Time holds 32-bit seconds).
constexpr double kMaxStamp = 4294967294.0;

// Stamp of frame i of a folder or video.
double frameStamp(const Options& opt, uint64_t i);

// Header of frame i of a folder or video.
std_msgs::Header syntheticHeader(const Options& opt, uint64_t i, ros::Time* receive);

enum class InputKind
{
  Bag,
  Folder,
  Video,
  Missing
};

InputKind inputKind(const std::string& path);

// Opens IN as a bag, folder or video; returns the error or an empty string.
std::string openSource(const Options& opt, InputKind kind, std::unique_ptr<Source>* source);

// The sources' factories (each in its file); `*error` is empty or why the input cannot be read.
std::unique_ptr<Source> openBagSource(const std::string& path, const std::string& topic, std::string* error);
std::unique_ptr<Source> openFolderSource(const Options& opt, const std::string& dir, std::string* error);
std::unique_ptr<Source> openVideoSource(const Options& opt, const std::string& path, std::string* error);

/// One PNG file as frame `header`: the image, or in frame->skipped why not (too large by its header: not
/// decoded; unreadable; an unsupported layout). folder_source.cpp.
void readPng(const std::string& file, const std_msgs::Header& header, Frame* frame);

bool fileReadable(const std::string& path);

std::string lower(std::string s);

bool endsWith(const std::string& s, const std::string& suffix);

}  // namespace track_bag
}  // namespace torso_tracker
