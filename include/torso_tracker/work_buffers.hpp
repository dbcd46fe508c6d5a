// When a work buffer kept from frame to frame gives its memory back (issue 19): buffers that only grow
// keep the size of the largest frame ever seen (one 8000x3000 frame held ~200 MB for ever).
#pragma once

#include <cstddef>

namespace torso_tracker
{

/// Counts the frames in a row whose need is far below what a buffer holds, and says when to release it.
/// Buffers up to kKeepBytes are always kept, so steady streams never reallocate.
class BufferShrinkPolicy
{
public:
  static constexpr std::size_t kKeepBytes = std::size_t(4) << 20;  ///< always kept [bytes]
  static constexpr int kSmallFrames = 20;  ///< frames in a row needing < 1/4 of the buffer before it goes
  /// A buffer above this is never kept past its frame (a thread-local one may be on a thread that gets no
  /// further frame: nodelet callbacks move between the manager's threads) [bytes].
  static constexpr std::size_t kMaxKeptBytes = std::size_t(32) << 20;

  /// Call once a frame with the bytes held and the bytes this frame needs; true: release the buffer now.
  bool release(std::size_t held, std::size_t need)
  {
    if (held <= kKeepBytes || held <= 4 * need)
    {
      small_frames_ = 0;
      return false;
    }
    if (++small_frames_ < kSmallFrames)
      return false;
    small_frames_ = 0;
    return true;
  }

private:
  int small_frames_ = 0;
};

}  // namespace torso_tracker
