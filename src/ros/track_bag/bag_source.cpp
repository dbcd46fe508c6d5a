#include "source.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

namespace torso_tracker
{
namespace track_bag
{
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
  // rosbag takes the version from "#ROS%s V%d.%d" of everything up to the first '\n' (so "#ROSBAG V2.0 junk\n"
  // is a 2.0 bag too, fuzz_track_bag_bag's third find), its %s into a 100-byte buffer.
  constexpr size_t kMaxVersionLine = 4096;  // a real one is 13 bytes
  std::string line;
  for (char c; line.size() <= kMaxVersionLine && f.get(c) && c != '\n';)
    line.push_back(c);
  if (line.size() > kMaxVersionLine)
    return "its first line (the version) is longer than " + std::to_string(kMaxVersionLine) + " bytes";
  const size_t name_end = line.find_first_of(" \t\r\v\f", 4);
  if (line.compare(0, 4, "#ROS") == 0 && (name_end == std::string::npos ? line.size() : name_end) - 4 >= 100)
    return "its version line names a format longer than 99 characters";
  char name[100];
  int major = 0, minor = 0;
  if (std::sscanf(line.c_str(), "#ROS%99s V%d.%d", name, &major, &minor) != 3 || major * 100 + minor != 200)
    return std::string();  // not a 2.0 bag: rosbag says what it is
  // rosbag allocates and parses what a record's lengths claim: a few bytes could cost 4 GB or read past a buffer.
  // Every record (header, chunk and the records of an uncompressed one, connection, index, chunk info) must fit.
  f.clear();
  return walkRecords(f, line.size() + 1, size, "file");
}

namespace
{
// Whether the data length of a serialized sensor_msgs/Image (seq, stamp, frame_id, height, width, encoding,
// is_bigendian, step, data) fits in it: "" or what is wrong. A string past the end is the deserializer's to refuse
// (it checks before allocating).
std::string imageDataError(const std::vector<uint8_t>& b)
{
  uint64_t pos = 12;
  for (const uint64_t after : {8, 5})  // frame_id, then height and width; encoding, then is_bigendian and step
  {
    if (pos + 4 > b.size())
      return std::string();
    pos += 4 + le32(b.data() + pos) + after;
  }
  if (pos + 4 > b.size())
    return std::string();
  const uint64_t claimed = le32(b.data() + pos);
  if (claimed > b.size() - pos - 4)
    return "its image data claims " + std::to_string(claimed) + " bytes, beyond the end of the " +
           std::to_string(b.size()) + "-byte message";
  return std::string();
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
      if (!m.isType<sensor_msgs::Image>())
        throw std::runtime_error("not a sensor_msgs/Image");
      // ros::serialization resizes Image::data to the claimed length before checking it fits (fuzzed: 4 GB zeroed).
      const uint32_t size = m.size();
      if (size > kMaxChunkBytes)
        throw std::runtime_error("the message claims " + std::to_string(size) + " bytes, more than a chunk holds");
      bytes_.resize(size);
      ros::serialization::OStream out(bytes_.data(), size);
      m.write(out);
      const std::string bad = imageDataError(bytes_);
      if (!bad.empty())
        throw std::runtime_error(bad);
      auto image = boost::make_shared<sensor_msgs::Image>();
      ros::serialization::IStream in(bytes_.data(), size);
      ros::serialization::deserialize(in, *image);
      frame->image = image;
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
  std::vector<uint8_t> bytes_;  // the serialized message being read
};

}  // namespace

std::unique_ptr<Source> openBagSource(const std::string& path, const std::string& topic, std::string* error)
{
  auto bag = std::make_unique<BagSource>();
  *error = bag->open(path, topic);
  return bag;
}

}  // namespace track_bag
}  // namespace torso_tracker
