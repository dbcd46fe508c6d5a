// The inputs of track_bag (track_bag_input.hpp): a bag topic, a folder of PNGs or a video.
#include <torso_tracker/ros/track_bag_input.hpp>

#include <torso_tracker/pipeline.hpp>

#include <cv_bridge/cv_bridge.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

namespace torso_tracker
{
namespace track_bag
{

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

// Stamp of frame i of a folder or video.
double frameStamp(const InputOptions& opt, uint64_t i)
{
  return opt.start + static_cast<double>(i) / opt.fps;
}

// Width and height from a PNG's IHDR chunk (bytes 16..23 of the file); false if it does not start like a PNG.
bool pngHeaderSize(const std::string& file, uint32_t* width, uint32_t* height)
{
  std::ifstream f(file, std::ios::binary);
  unsigned char b[24] = {0};
  f.read(reinterpret_cast<char*>(b), sizeof b);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (f.gcount() != static_cast<std::streamsize>(sizeof b) || std::memcmp(b, kSignature, 8) != 0 ||
      std::memcmp(b + 12, "IHDR", 4) != 0)
    return false;
  auto be32 = [](const unsigned char* p) {
    return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
  };
  *width = be32(b + 16);
  *height = be32(b + 20);
  return true;
}

// Why a PNG must not be decoded (larger than the tracker's size limit, read from its header), or "".
std::string pngTooLarge(const std::string& file)
{
  uint32_t w = 0, h = 0;
  if (!pngHeaderSize(file, &w, &h))
    return std::string();  // not a PNG header: imread reports it
  const PipelineParams limits;
  if (w <= static_cast<uint32_t>(limits.max_image_side) && h <= static_cast<uint32_t>(limits.max_image_side) &&
      static_cast<uint64_t>(w) * h <= static_cast<uint64_t>(limits.max_image_pixels))
    return std::string();
  return "'" + file + "' is " + std::to_string(w) + "x" + std::to_string(h) + " by its header, beyond the size limit (" +
         std::to_string(limits.max_image_side) + " px a side, " + std::to_string(limits.max_image_pixels) +
         " px); not decoded";
}

void readPng(const std::string& file, const std_msgs::Header& header, Frame* frame)
{
  frame->image.reset();
  frame->skipped.clear();
  frame->skipped = pngTooLarge(file);
  if (!frame->skipped.empty())
    return;
  cv::Mat img;
  try
  {
    img = cv::imread(file, cv::IMREAD_UNCHANGED);
  }
  catch (const cv::Exception& e)
  {
    frame->skipped = "cannot decode '" + file + "': " + e.what();
    return;
  }
  if (img.empty())
  {
    frame->skipped = "cannot read '" + file + "' (not a PNG, truncated or unreadable)";
    return;
  }
  std::string encoding;
  if (img.depth() == CV_8U && img.channels() == 1)
    encoding = sensor_msgs::image_encodings::MONO8;
  else if (img.depth() == CV_8U && img.channels() == 3)
    encoding = sensor_msgs::image_encodings::BGR8;
  else if (img.depth() == CV_8U && img.channels() == 4)
    encoding = sensor_msgs::image_encodings::BGRA8;
  else if (img.depth() == CV_16U && img.channels() == 1)
    encoding = sensor_msgs::image_encodings::MONO16;
  else if (img.depth() == CV_16U)
  {
    // 16-bit colour: to 8-bit grey, as the nodelet has no 16-bit colour input.
    cv::Mat grey;
    cv::cvtColor(img, grey, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    grey.convertTo(img, CV_8U, 1.0 / 257.0);
    encoding = sensor_msgs::image_encodings::MONO8;
  }
  else
  {
    frame->skipped = "'" + file + "' has an unsupported layout (" + std::to_string(img.channels()) +
                     " channels, depth " + std::to_string(img.depth()) + ")";
    return;
  }
  frame->image = cv_bridge::CvImage(header, encoding, img).toImageMsg();
}

namespace
{
uint32_t le32(const unsigned char* p)
{
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}

// The value of field `name` of a bag record header (4-byte length, "name=value", repeated), or "".
std::string headerField(const std::string& header, const std::string& name)
{
  for (size_t pos = 0; pos + 4 <= header.size();)
  {
    const uint32_t n = le32(reinterpret_cast<const unsigned char*>(header.data() + pos));
    if (n > header.size() - pos - 4)
      break;
    const std::string field = header.substr(pos + 4, n);
    if (field.compare(0, name.size() + 1, name + "=") == 0)
      return field.substr(name.size() + 1);
    pos += 4 + n;
  }
  return std::string();
}
}  // namespace

constexpr uint64_t kMaxChunkBytes = uint64_t(512) << 20;

namespace
{
// Whether the header's fields (4-byte length, "name=value") each fit in it: rosbag's header parser reads what a
// field length claims.
bool fieldsFit(const std::string& header)
{
  for (size_t pos = 0; pos < header.size();)
  {
    if (header.size() - pos < 4)
      return false;
    const uint32_t n = le32(reinterpret_cast<const unsigned char*>(header.data() + pos));
    if (n > header.size() - pos - 4)
      return false;
    pos += 4 + n;
  }
  return true;
}

// The records of [pos, end) of `f`: each must fit in the range with its fields; an uncompressed chunk's records are
// walked too. Returns "" or what is wrong.
std::string walkRecords(std::ifstream& f, uint64_t pos, uint64_t end, const std::string& where)
{
  while (pos < end)
  {
    unsigned char len[4];
    const std::string at = "record at byte " + std::to_string(pos);
    f.seekg(static_cast<std::streamoff>(pos));
    if (end - pos < 4 || !f.read(reinterpret_cast<char*>(len), 4))
      return at + " is cut off (" + where + " ends at byte " + std::to_string(end) + ")";
    const uint64_t header_len = le32(len);
    if (header_len > end - pos - 4)
      return at + " claims a " + std::to_string(header_len) + "-byte header, beyond the end of the " + where +
             " (byte " + std::to_string(end) + ")";
    std::string header(header_len, '\0');
    f.read(&header[0], static_cast<std::streamsize>(header_len));
    if (!fieldsFit(header))
      return at + " has a header field longer than its header";
    if (end - pos - 4 - header_len < 4 || !f.read(reinterpret_cast<char*>(len), 4))
      return at + " is cut off (" + where + " ends at byte " + std::to_string(end) + ")";
    const uint64_t data_len = le32(len);
    if (data_len > end - pos - 8 - header_len)
      return at + " claims " + std::to_string(data_len) + " bytes of data, beyond the end of the " + where +
             " (byte " + std::to_string(end) + ")";
    const std::string chunk_size = headerField(header, "size");
    if (headerField(header, "op") == "\x05" && chunk_size.size() == 4)
    {
      // Uncompressed: its data is the chunk. Compressed: at most 4096:1 (bz2 of black frames is ~1700:1).
      const uint64_t claimed = le32(reinterpret_cast<const unsigned char*>(chunk_size.data()));
      const bool none = headerField(header, "compression") == "none";
      const uint64_t limit = none ? data_len : std::min(kMaxChunkBytes, 4096 * data_len + (uint64_t(1) << 20));
      if (claimed > limit)
        return at + " is a chunk claiming " + std::to_string(claimed) + " bytes uncompressed from " +
               std::to_string(data_len) + " (at most " + std::to_string(limit) + ")";
      const uint64_t data = pos + 8 + header_len;
      const std::string inner = none ? walkRecords(f, data, data + data_len, "chunk") : std::string();
      if (!inner.empty())
        return inner;
    }
    pos += 8 + header_len + data_len;
  }
  return std::string();
}
}  // namespace

std::string bagStructureError(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  f.seekg(0, std::ios::end);
  const uint64_t size = static_cast<uint64_t>(std::max<std::streamoff>(0, f.tellg()));
  f.seekg(0);
  char magic[13] = {0};
  f.read(magic, sizeof magic);
  if (f.gcount() != 13 || std::memcmp(magic, "#ROSBAG V2.0\n", 13) != 0)
    return std::string();  // not a 2.0 bag: rosbag says what it is
  // rosbag allocates and parses what a record's lengths claim: a few bytes could cost 4 GB or read past a buffer.
  // Every record (header, chunk and the records of an uncompressed one, connection, index, chunk info) must fit.
  return walkRecords(f, 13, size, "file");
}

namespace
{
// Header of frame i of a folder or video.
std_msgs::Header syntheticHeader(const InputOptions& opt, uint64_t i, ros::Time* receive)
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

class BagSource : public Source
{
public:
  // Returns an empty string or the error; checks the topic and its type.
  std::string open(const std::string& path, const std::string& topic)
  {
    path_ = path;
    topic_ = topic;
    if (!fileReadable(path))
      return "cannot read input bag '" + path + "': no such file or not readable";
    const std::string broken = bagStructureError(path);
    if (!broken.empty())
      return "cannot open input bag '" + path + "': " + broken;
    try
    {
      bag_.open(path, rosbag::bagmode::Read);
    }
    catch (const rosbag::BagException& e)
    {
      return "cannot open input bag '" + path + "': " + e.what();
    }
    std::set<std::string> topics;
    std::string datatype;
    {
      rosbag::View all(bag_);
      for (const rosbag::ConnectionInfo* c : all.getConnections())
      {
        topics.insert(c->topic);
        if (c->topic == topic)
          datatype = c->datatype;
      }
    }
    if (topics.count(topic) == 0)
    {
      std::string list;
      for (const std::string& t : topics)
        list += (list.empty() ? "" : ", ") + t;
      return "topic '" + topic + "' is not in '" + path + "' (topics: " + (list.empty() ? "none" : list) +
             "); choose one with --topic";
    }
    if (datatype != "sensor_msgs/Image")
      return "topic '" + topic + "' has type " + datatype + ", expected sensor_msgs/Image";
    view_ = std::make_unique<rosbag::View>(bag_, rosbag::TopicQuery(topic));
    it_ = view_->begin();
    return std::string();
  }

  bool next(Frame* frame) override
  {
    if (it_ == view_->end())
      return false;
    const uint64_t index = index_++;
    try
    {
      const rosbag::MessageInstance& m = *it_;
      frame->receive_time = m.getTime();
      frame->image = m.instantiate<sensor_msgs::Image>();
      if (!frame->image)
        throw std::runtime_error("not a sensor_msgs/Image");
      frame->skipped.clear();
      ++it_;
    }
    catch (const std::exception& e)
    {
      // A corrupted bag: name the message (a StreamOverrunException says only "Buffer Overrun").
      char when[48];
      std::snprintf(when, sizeof when, "%u.%09u", frame->receive_time.sec, frame->receive_time.nsec);
      throw std::runtime_error("cannot read message " + std::to_string(index) + " (counting from 0) on '" + topic_ +
                               "' of '" + path_ + "', received at " + when + " s: " + e.what());
    }
    return true;
  }

  int64_t total() const override { return view_ ? static_cast<int64_t>(view_->size()) : 0; }
  bool rewind() override
  {
    index_ = 0;
    view_ = std::make_unique<rosbag::View>(bag_, rosbag::TopicQuery(topic_));
    it_ = view_->begin();
    return true;
  }
  std::string describe() const override { return "topic " + topic_; }
  std::string emptyError() const override { return "topic '" + topic_ + "' has no messages"; }

private:
  std::string path_, topic_;
  rosbag::Bag bag_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;
  uint64_t index_ = 0;
};

class FolderSource : public Source
{
public:
  explicit FolderSource(const InputOptions& opt) : opt_(opt) {}

  std::string open(const std::string& dir)
  {
    dir_ = dir;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    {
      const std::filesystem::path& p = it->path();
      std::error_code type_ec;
      if (lower(p.extension().string()) == ".png" && std::filesystem::is_regular_file(p, type_ec))
        files_.push_back(p.string());
      else
        ++ignored_;
    }
    if (ec)
      return "cannot list folder '" + dir + "': " + ec.message();
    if (files_.empty())
      return "folder '" + dir + "' has no .png files" +
             (ignored_ ? " (" + std::to_string(ignored_) + " other entries)" : std::string());
    std::sort(files_.begin(), files_.end());
    return std::string();
  }

  bool next(Frame* frame) override
  {
    if (index_ >= files_.size())
      return false;
    const std::string& file = files_[index_];
    const std_msgs::Header header = syntheticHeader(opt_, index_, &frame->receive_time);
    ++index_;
    readPng(file, header, frame);
    return true;
  }

  int64_t total() const override { return static_cast<int64_t>(files_.size()); }
  std::vector<std::string> inputFiles() const override { return files_; }
  bool rewind() override
  {
    index_ = 0;
    return true;
  }
  std::string describe() const override
  {
    char fps[32];
    std::snprintf(fps, sizeof fps, "%g", opt_.fps);
    return "folder, " + std::to_string(files_.size()) + " PNG files" +
           (ignored_ ? ", " + std::to_string(ignored_) + " other entries ignored" : std::string()) + ", " + fps +
           " fps";
  }

private:
  const InputOptions opt_;
  std::string dir_;
  std::vector<std::string> files_;
  size_t ignored_ = 0;
  size_t index_ = 0;
};

class VideoSource : public Source
{
public:
  explicit VideoSource(const InputOptions& opt) : opt_(opt) {}

  std::string open(const std::string& path)
  {
    path_ = path;
    if (!fileReadable(path))
      return "cannot read input '" + path + "': no such file or not readable";
    try
    {
      cap_.open(path);
    }
    catch (const cv::Exception& e)
    {
      return "cannot open '" + path + "' as a video: " + e.what();
    }
    if (!cap_.isOpened())
      return "cannot open '" + path + "' as a video (not a bag, not a folder, and OpenCV's VideoCapture cannot "
             "decode it)";
    const double n = cap_.get(cv::CAP_PROP_FRAME_COUNT);
    total_ = n > 0 && std::isfinite(n) ? static_cast<int64_t>(n) : -1;
    // Check that a frame decodes before an output is created.
    if (!readFrame(&first_))
      return "video '" + path + "' has no frame that can be decoded";
    have_first_ = true;
    return std::string();
  }

  bool next(Frame* frame) override
  {
    cv::Mat bgr;
    if (have_first_)
    {
      bgr = first_;
      first_.release();
      have_first_ = false;
    }
    else if (!readFrame(&bgr))
      return false;
    const std_msgs::Header header = syntheticHeader(opt_, index_++, &frame->receive_time);
    frame->skipped.clear();
    if (opt_.camera && bgr.depth() == CV_8U && (bgr.channels() == 3 || bgr.channels() == 1))
    {
      const char* encoding = bgr.channels() == 3 ? sensor_msgs::image_encodings::BGR8.c_str() :
                                                   sensor_msgs::image_encodings::MONO8.c_str();
      frame->image = cv_bridge::CvImage(header, encoding, bgr).toImageMsg();
      return true;
    }
    cv::Mat grey;
    if (bgr.channels() == 1)
      grey = bgr;
    else
      cv::cvtColor(bgr, grey, bgr.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    if (grey.depth() != CV_8U)
      grey.convertTo(grey, CV_8U, grey.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
    frame->skipped.clear();
    frame->image = cv_bridge::CvImage(header, sensor_msgs::image_encodings::MONO8, grey).toImageMsg();
    return true;
  }

  int64_t total() const override { return total_; }
  std::string describe() const override
  {
    char text[64];
    std::snprintf(text, sizeof text, "video, %g fps stamps%s", opt_.fps, opt_.camera ? ", colour" : "");
    return text;
  }
  bool skip() override
  {
    if (have_first_)
    {
      first_.release();
      have_first_ = false;
      ++index_;
      return true;
    }
    try
    {
      if (!cap_.grab())
        return false;
    }
    catch (const cv::Exception&)
    {
      return false;
    }
    ++index_;
    return true;
  }

  bool rewind() override
  {
    cap_.release();
    first_.release();
    have_first_ = false;
    index_ = 0;
    try
    {
      return cap_.open(path_) && cap_.isOpened();
    }
    catch (const cv::Exception&)
    {
      return false;
    }
  }

private:
  bool readFrame(cv::Mat* out)
  {
    try
    {
      return cap_.read(*out) && !out->empty();
    }
    catch (const cv::Exception&)
    {
      return false;
    }
  }

  const InputOptions opt_;
  std::string path_;
  cv::VideoCapture cap_;
  int64_t total_ = -1;
  cv::Mat first_;
  bool have_first_ = false;
  uint64_t index_ = 0;
};
}  // namespace

std::string openBag(const std::string& path, const std::string& topic, std::unique_ptr<Source>* source)
{
  auto bag = std::make_unique<BagSource>();
  const std::string error = bag->open(path, topic);
  *source = std::move(bag);
  return error;
}

std::string openFolder(const std::string& dir, const InputOptions& opt, std::unique_ptr<Source>* source)
{
  auto folder = std::make_unique<FolderSource>(opt);
  const std::string error = folder->open(dir);
  *source = std::move(folder);
  return error;
}

std::string openVideo(const std::string& path, const InputOptions& opt, std::unique_ptr<Source>* source)
{
  auto video = std::make_unique<VideoSource>(opt);
  const std::string error = video->open(path);
  *source = std::move(video);
  return error;
}

}  // namespace track_bag
}  // namespace torso_tracker
