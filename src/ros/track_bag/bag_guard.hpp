// What track_bag checks of an input bag before rosbag or ros::serialization allocate or read what its bytes claim
// (issue 19, hostile bags): the records' lengths before rosbag opens the file (bagStructureError), and every
// message's array lengths before it is deserialized (BagMessageReader). Every bag message track_bag reads (the
// image topic in bag_source.cpp, --camera-info-topic in depth_input.cpp) goes through here.
#pragma once

#include <rosbag/bag.h>
#include <rosbag/message_instance.h>

#include <boost/shared_ptr.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace torso_tracker
{
namespace track_bag
{

/// The most a chunk may claim uncompressed, and a message may be.
constexpr uint64_t kMaxChunkBytes = uint64_t(512) << 20;

/// Why a bag file must not be handed to rosbag (a record whose lengths reach beyond the end of the file, a chunk
/// claiming more uncompressed bytes than it can hold: 512 MB, 4096:1, its own size when uncompressed; rosbag
/// allocates what they claim before reading), or "".
std::string bagStructureError(const std::string& path);

/// Opens `path` for reading into *bag once bagStructureError passes: "" or the error ("cannot read input bag ...",
/// "cannot open input bag '...': ...").
std::string openInputBag(const std::string& path, rosbag::Bag* bag);

/// Reads the messages of one topic of one bag. ros::serialization resizes a vector to its claimed length before
/// it checks the message holds it (a 240-byte Image claiming 4 GB of data zeroed 4 GB), so read() copies the
/// message's bytes (at most kMaxChunkBytes), checks every array's claimed length against the bytes left, and only
/// then deserializes.
class BagMessageReader
{
public:
  BagMessageReader(const std::string& path, const std::string& topic) : path_(path), topic_(topic) {}

  /// Message `index` (counting from 0) of the topic as an M (sensor_msgs::Image or sensor_msgs::CameraInfo).
  /// Throws std::runtime_error "cannot read message N (counting from 0) on 'T' of 'P', received at S s: why"
  /// (not an M; its size; "its D (distortion) claims 536870911 values of 8 bytes, beyond the end of the
  /// 351-byte message"; a StreamOverrun's "Buffer Overrun").
  template <class M>
  boost::shared_ptr<M> read(const rosbag::MessageInstance& m, uint64_t index);

private:
  std::string path_, topic_;
  std::vector<uint8_t> bytes_;  ///< the serialized message being read, reused
};

}  // namespace track_bag
}  // namespace torso_tracker
