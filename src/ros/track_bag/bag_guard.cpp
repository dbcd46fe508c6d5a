#include "bag_guard.hpp"

#include "source.hpp"

#include <ros/serialization.h>
#include <roslz4/lz4s.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <bzlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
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

// Bytes of a bag to walk: the file, or a decompressed chunk. read() is false when [pos, pos + n) is not there.
class Bytes
{
public:
  virtual ~Bytes() = default;
  virtual bool read(uint64_t pos, void* out, uint64_t n) = 0;
};

class FileBytes : public Bytes
{
public:
  explicit FileBytes(std::ifstream& f) : f_(f) {}
  bool read(uint64_t pos, void* out, uint64_t n) override
  {
    f_.clear();
    f_.seekg(static_cast<std::streamoff>(pos));
    return static_cast<bool>(f_.read(static_cast<char*>(out), static_cast<std::streamsize>(n)));
  }

private:
  std::ifstream& f_;
};

class MemoryBytes : public Bytes
{
public:
  explicit MemoryBytes(const std::vector<char>& b) : b_(b) {}
  bool read(uint64_t pos, void* out, uint64_t n) override
  {
    if (pos > b_.size() || n > b_.size() - pos)
      return false;
    std::memcpy(out, b_.data() + pos, n);
    return true;
  }

private:
  const std::vector<char>& b_;
};

// A chunk's records as walkRecords saw them: record start (counting from the chunk's data) -> op. rosbag reads a
// message at an index entry's offset, passing over connection and message definition records first.
using ChunkRecords = std::map<uint64_t, char>;

// Whether an index entry's offset is a record of the chunk whose records are `chunk`, and the connection and
// message definition records rosbag passes over from there end inside it (on the message; another op is
// rosbag's to name).
bool reachesRecord(const ChunkRecords& chunk, uint64_t offset)
{
  auto it = chunk.find(offset);
  while (it != chunk.end() && (it->second == '\x07' || it->second == '\x01'))
    ++it;
  return it != chunk.end();
}

// Why a bz2 or lz4 chunk's data (`compressed`) does not decompress to exactly `claimed` bytes (into *out), or "".
std::string decompress(const std::string& compression, std::vector<char>& compressed, uint64_t claimed,
                       std::vector<char>* out)
{
  out->assign(claimed + 1, '\0');  // one byte more: a chunk longer than it claims does not fit exactly
  unsigned int got = static_cast<unsigned int>(out->size());
  bool ok = false;
  if (compression == "bz2")
    ok = BZ2_bzBuffToBuffDecompress(out->data(), &got, compressed.data(), static_cast<unsigned int>(compressed.size()),
                                    0, 0) == BZ_OK;
  else if (compression == "lz4")
    ok = roslz4_buffToBuffDecompress(compressed.data(), static_cast<unsigned int>(compressed.size()), out->data(),
                                     &got) == ROSLZ4_OK;
  if (!ok)
    return "does not decompress (" + compression + ") into the " + std::to_string(claimed) + " bytes it claims";
  if (got != claimed)
    return "decompresses to " + std::to_string(got) + " bytes, not the " + std::to_string(claimed) + " it claims";
  out->resize(claimed);
  return std::string();
}

std::string walkRecords(Bytes& bytes, uint64_t pos, uint64_t end, const std::string& where, ChunkRecords* seen,
                        const std::string& within = std::string(), std::map<uint64_t, std::string>* top = nullptr);

// The record at `pos` of [pos, end): its header and data length must fit in the range, its header's fields in it.
// Returns "" (with *header and *data_len) or what is wrong.
std::string readRecord(Bytes& bytes, uint64_t pos, uint64_t end, const std::string& where, const std::string& at,
                       std::string* header, uint64_t* data_len)
{
  unsigned char len[4];
  if (end - pos < 4 || !bytes.read(pos, len, 4))
    return at + " is cut off (" + where + " ends at byte " + std::to_string(end) + ")";
  const uint64_t header_len = le32(len);
  if (header_len > end - pos - 4)
    return at + " claims a " + std::to_string(header_len) + "-byte header, beyond the end of the " + where +
           " (byte " + std::to_string(end) + ")";
  header->assign(header_len, '\0');
  bytes.read(pos + 4, &(*header)[0], header_len);
  if (!fieldsFit(*header))
    return at + " has a header field longer than its header";
  if (end - pos - 4 - header_len < 4 || !bytes.read(pos + 4 + header_len, len, 4))
    return at + " is cut off (" + where + " ends at byte " + std::to_string(end) + ")";
  *data_len = le32(len);
  if (*data_len > end - pos - 8 - header_len)
    return at + " claims " + std::to_string(*data_len) + " bytes of data, beyond the end of the " + where +
           " (byte " + std::to_string(end) + ")";
  return std::string();
}

// A chunk record (op 0x05) at `pos` whose data is [data, data + data_len): its records walked (a compressed chunk
// decompressed first) into *chunk (record start counting from the chunk's data -> op). "" or what is wrong.
std::string walkChunk(Bytes& bytes, const std::string& header, uint64_t pos, uint64_t data, uint64_t data_len,
                      const std::string& at, ChunkRecords* chunk)
{
  // Uncompressed: its data is the chunk. Compressed: at most 4096:1 (bz2 of black frames is ~1700:1).
  const uint64_t claimed = le32(reinterpret_cast<const unsigned char*>(headerField(header, "size").data()));
  const std::string compression = headerField(header, "compression");
  const bool none = compression == "none";
  const uint64_t limit = none ? data_len : std::min(kMaxChunkBytes, 4096 * data_len + (uint64_t(1) << 20));
  if (claimed > limit)
    return at + " is a chunk claiming " + std::to_string(claimed) + " bytes uncompressed from " +
           std::to_string(data_len) + " (at most " + std::to_string(limit) + ")";
  chunk->clear();
  if (none)
  {
    ChunkRecords in_file;
    const std::string inner = walkRecords(bytes, data, data + data_len, "chunk", &in_file);
    for (const auto& r : in_file)
      (*chunk)[r.first - data] = r.second;
    return inner;
  }
  if (compression != "bz2" && compression != "lz4")
    return at + " is a chunk of unknown compression '" + compression + "'";  // rosbag's: none, bz2, lz4
  // rosbag reads a record inside a decompressed chunk without any bounds check (and copies a message's claimed
  // length out of it): the records must fit in what it decompresses to.
  std::vector<char> compressed(data_len), plain;
  bytes.read(data, compressed.data(), data_len);
  const std::string broken = decompress(compression, compressed, claimed, &plain);
  if (!broken.empty())
    return at + " is a chunk that " + broken;
  MemoryBytes in_chunk(plain);
  return walkRecords(in_chunk, 0, claimed, "chunk", chunk,
                     " of the " + compression + " chunk at byte " + std::to_string(pos) + " (decompressed)");
}

// An index data record (op 0x04, version 1) whose data is [data, data + data_len): count entries of time (8 bytes)
// and offset (4) into the chunk before it, each of which must be one of that chunk's records. "" or what is wrong.
std::string indexError(Bytes& bytes, const std::string& header, uint64_t data, uint64_t data_len,
                       const ChunkRecords& chunk, const std::string& at)
{
  const std::string count = headerField(header, "count");
  if (count.size() != 4 || headerField(header, "ver") != std::string("\x01\x00\x00\x00", 4))
    return at + " is an index record of an unknown version or without a count";
  const uint64_t n = le32(reinterpret_cast<const unsigned char*>(count.data()));
  if (n * 12 != data_len)
    return at + " is an index record of " + std::to_string(n) + " entries in " + std::to_string(data_len) +
           " bytes (12 each)";
  for (uint64_t i = 0; i < n; ++i)
  {
    unsigned char offset[4];
    bytes.read(data + 12 * i + 8, offset, 4);
    if (!reachesRecord(chunk, le32(offset)))
      return at + " is an index record whose entry " + std::to_string(i) + " (offset " + std::to_string(le32(offset)) +
             ") is not a record of the chunk before it";
  }
  return std::string();
}

// The records of [pos, end) of `bytes`: each must fit in the range with its fields; a chunk's records are walked
// too (a compressed one decompressed), and the index entries after it must each point at one of its records
// (rosbag reads at an entry's offset without a bounds check).
// `where` names the range ("file", "chunk"), `within` what the byte offsets count in (a decompressed chunk); *seen
// (inside a chunk) gets its records' ops, *top (of the file) its records' headers. Returns "" or what is wrong.
std::string walkRecords(Bytes& bytes, uint64_t pos, uint64_t end, const std::string& where, ChunkRecords* seen,
                        const std::string& within, std::map<uint64_t, std::string>* top)
{
  ChunkRecords chunk;  // of the last chunk walked here
  while (pos < end)
  {
    const std::string at = "record at byte " + std::to_string(pos) + within;
    std::string header;
    uint64_t data_len = 0;
    std::string broken = readRecord(bytes, pos, end, where, at, &header, &data_len);
    if (!broken.empty())
      return broken;
    const std::string op = headerField(header, "op");
    if (seen)
      (*seen)[pos] = op.size() == 1 ? op[0] : '\0';
    const uint64_t data = pos + 8 + header.size();
    if (op == "\x07")
    {
      // rosbag parses a connection record's data as a header too (the connection header: topic, type, ...).
      std::string fields(data_len, '\0');
      bytes.read(data, &fields[0], data_len);
      if (!fieldsFit(fields))
        return at + " is a connection record whose connection header has a field longer than it";
    }
    if (top)
      (*top)[pos] = header;
    if (op == "\x05" && headerField(header, "size").size() == 4 && !seen)
      broken = walkChunk(bytes, header, pos, data, data_len, at, &chunk);
    else if (op == "\x04" && !seen)
      broken = indexError(bytes, header, data, data_len, chunk, at);
    if (!broken.empty())
      return broken;
    pos += 8 + header.size() + data_len;
  }
  return std::string();
}

// The positions rosbag seeks to once it has the bag header (op 0x03): index_pos, where it reads conn_count
// connection (0x07) then chunk_count chunk info (0x06) records one after the other, and each chunk info's chunk_pos,
// a chunk (0x05) followed by the index records (0x04) of its count connections. Each must be such a record of the
// walk (`top`: record start -> header), or rosbag parses whatever is there. "" or what is wrong.
std::string positionsError(const std::map<uint64_t, std::string>& top)
{
  auto field = [](const std::string& header, const char* name, size_t n) -> uint64_t {
    const std::string v = headerField(header, name);
    uint64_t x = 0;
    for (size_t i = v.size() == n ? n : 0; i-- > 0;)
      x = (x << 8) | static_cast<unsigned char>(v[i]);
    return x;
  };
  // Whether `count` records of op `op` follow one another from `it`, leaving it after them.
  auto run = [&top](std::map<uint64_t, std::string>::const_iterator* it, uint64_t count, char op) {
    for (; count > 0; --count, ++*it)
      if (*it == top.end() || headerField((*it)->second, "op") != std::string(1, op))
        return false;
    return true;
  };
  const auto bag_header = std::find_if(top.begin(), top.end(),
                                       [](const auto& r) { return headerField(r.second, "op") == "\x03"; });
  if (bag_header == top.end())
    return std::string();  // rosbag refuses a bag without one
  const uint64_t index_pos = field(bag_header->second, "index_pos", 8);
  const uint64_t connections = field(bag_header->second, "conn_count", 4);
  const uint64_t chunks = field(bag_header->second, "chunk_count", 4);
  auto it = top.find(index_pos);
  if (connections + chunks > 0 && (!run(&it, connections, '\x07') || !run(&it, chunks, '\x06')))
    return "its index (byte " + std::to_string(index_pos) + ") is not the " + std::to_string(connections) +
           " connection and " + std::to_string(chunks) + " chunk info records the bag header claims";
  for (const auto& r : top)
  {
    if (headerField(r.second, "op") != "\x06")
      continue;
    const uint64_t chunk_pos = field(r.second, "chunk_pos", 8);
    auto chunk = top.find(chunk_pos);
    if (!run(&chunk, 1, '\x05') || !run(&chunk, field(r.second, "count", 4), '\x04'))
      return "the chunk info record at byte " + std::to_string(r.first) + " points at byte " +
             std::to_string(chunk_pos) + ", not a chunk followed by the index records of its " +
             std::to_string(field(r.second, "count", 4)) + " connections";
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
  FileBytes file(f);
  std::map<uint64_t, std::string> top;  // record start -> header
  const std::string error = walkRecords(file, line.size() + 1, size, "file", nullptr, std::string(), &top);
  return error.empty() ? positionsError(top) : error;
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
