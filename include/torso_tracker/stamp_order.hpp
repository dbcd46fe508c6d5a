// "Time went backwards" (a looping bag, a restarted driver), detected here only: the core's tracker, the
// ROS layer's FrameProcessor and the nodelets all ask a StampOrder.
#pragma once

namespace torso_tracker
{

/// Remembers the last stamp seen. `Stamp` needs operator< (double for the core, ros::Time for the ROS layer).
template <class Stamp>
class StampOrder
{
public:
  /// True when `stamp` is earlier than the previous one; a repeated stamp is not a jump. Remembers `stamp`.
  bool wentBackwards(const Stamp& stamp)
  {
    const bool backwards = isBefore(stamp);
    has_stamp_ = true;
    last_ = stamp;
    return backwards;
  }
  /// The check of wentBackwards without remembering `stamp`.
  bool isBefore(const Stamp& stamp) const { return has_stamp_ && stamp < last_; }
  /// After a reset: the next stamp starts a new time line.
  void forget() { has_stamp_ = false; last_ = Stamp(); }
  bool hasStamp() const { return has_stamp_; }

private:
  bool has_stamp_ = false;
  Stamp last_ = Stamp();
};

}  // namespace torso_tracker
