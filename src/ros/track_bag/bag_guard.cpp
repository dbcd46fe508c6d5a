#include "bag_guard.hpp"

#include "source.hpp"

#include <ros/serialization.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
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


std::string openInputBag(const std::string& path, rosbag::Bag* bag)
{
  if (!fileReadable(path))
    return "cannot read input bag '" + path + "': no such file or not readable";
  const std::string broken = bagStructureError(path);
  if (!broken.empty())
    return "cannot open input bag '" + path + "': " + broken;
  try
  {
    bag->open(path, rosbag::bagmode::Read);
  }
  catch (const rosbag::BagException& e)
  {
    return "cannot open input bag '" + path + "': " + e.what();
  }
  return std::string();
}

namespace
{
// What read() says of the k-th array (counting from 0, in the order the message holds them) of an M.
template <class M>
std::string arrayName(size_t k)
{
  return "array " + std::to_string(k) + " (counting from 0)";
}
template <>
std::string arrayName<sensor_msgs::Image>(size_t k)
{
  return k == 0 ? "image data" : "array " + std::to_string(k);
}
template <>
std::string arrayName<sensor_msgs::CameraInfo>(size_t k)
{
  return k == 0 ? "D (distortion)" : "array " + std::to_string(k);
}

// An IStream that checks each array's claimed length against the bytes left before the array's serializer
// resizes the vector to it (ros::serialization's VectorSerializer resizes first; its sizeof(T) * len also wraps
// in 32 bits). The serializers call the stream's next(), so nested messages and arrays are checked too.
// A string is safe as it is (advance() checks before the string is made); a fixed-size array has no length.
template <class M>
class CheckedIStream : public ros::serialization::IStream
{
public:
  CheckedIStream(uint8_t* data, uint32_t size) : IStream(data, size), size_(size) {}

  template <class T>
  void next(T& t)
  {
    ros::serialization::deserialize(*this, t);
  }

  template <class T, class A>
  void next(std::vector<T, A>& v)
  {
    const size_t k = arrays_++;
    if (getLength() >= 4)
    {
      uint32_t claimed;
      std::memcpy(&claimed, getData(), 4);
      // The smallest an element can be: a default one (empty strings and arrays); an empty message counts 1.
      const uint64_t element = std::max<uint32_t>(1, ros::serialization::serializationLength(T()));
      if (claimed * element > getLength() - 4)
        throw std::runtime_error("its " + arrayName<M>(k) + " claims " + std::to_string(claimed) +
                                 (element == 1 ? " bytes" : " values of " + std::to_string(element) + " bytes") +
                                 ", beyond the end of the " + std::to_string(size_) + "-byte message");
    }
    ros::serialization::deserialize(*this, v);
  }

private:
  uint32_t size_;
  size_t arrays_ = 0;
};
}  // namespace

template <class M>
boost::shared_ptr<M> BagMessageReader::read(const rosbag::MessageInstance& m, uint64_t index)
{
  try
  {
    if (!m.isType<M>())
      throw std::runtime_error(std::string("not a ") + ros::message_traits::datatype<M>());
    const uint32_t size = m.size();
    if (size > kMaxChunkBytes)
      throw std::runtime_error("the message claims " + std::to_string(size) + " bytes, more than a chunk holds");
    bytes_.resize(size);
    ros::serialization::OStream out(bytes_.data(), size);
    m.write(out);
    auto msg = boost::make_shared<M>();
    CheckedIStream<M> in(bytes_.data(), size);
    ros::serialization::deserialize(in, *msg);
    return msg;
  }
  catch (const std::exception& e)
  {
    // Name the message (a StreamOverrunException says only "Buffer Overrun").
    const ros::Time t = m.getTime();
    char when[48];
    std::snprintf(when, sizeof when, "%u.%09u", t.sec, t.nsec);
    throw std::runtime_error("cannot read message " + std::to_string(index) + " (counting from 0) on '" + topic_ +
                             "' of '" + path_ + "', received at " + when + " s: " + e.what());
  }
}

template boost::shared_ptr<sensor_msgs::Image> BagMessageReader::read(const rosbag::MessageInstance&, uint64_t);
template boost::shared_ptr<sensor_msgs::CameraInfo> BagMessageReader::read(const rosbag::MessageInstance&, uint64_t);

}  // namespace track_bag
}  // namespace torso_tracker
