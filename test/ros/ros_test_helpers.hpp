// Helpers shared by the gtest-based rostests: wait for a condition, collect a topic's messages.
#pragma once

#include <ros/ros.h>

#include <algorithm>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace torso_tracker
{
namespace test
{
const ros::WallDuration kTimeout(20.0);

/// Polls `condition` every 5 ms until it holds or `timeout` passes; returns its last value.
inline bool waitFor(const std::function<bool()>& condition, ros::WallDuration timeout = kTimeout)
{
  const ros::WallTime deadline = ros::WallTime::now() + timeout;
  while (ros::WallTime::now() < deadline)
  {
    if (condition())
      return true;
    ros::WallDuration(0.005).sleep();
  }
  return condition();
}

// Everything published on a topic, with the wall time it arrived.
template <typename M>
class Collector
{
public:
  explicit Collector(const std::string& topic, uint32_t queue = 1000)
  {
    sub_ = nh_.subscribe<M>(topic, queue, [this](const boost::shared_ptr<const M>& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back(*m);
      arrival_.push_back(ros::WallTime::now());
    });
  }
  size_t size()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_.size();
  }
  bool find(const ros::Time& stamp, M* out = nullptr, ros::WallTime* when = nullptr)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = 0; i < received_.size(); ++i)
      if (received_[i].header.stamp == stamp)
      {
        if (out)
          *out = received_[i];
        if (when)
          *when = arrival_[i];
        return true;
      }
    return false;
  }
  size_t count(const ros::Time& stamp)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::count_if(received_.begin(), received_.end(), [&](const M& m) { return m.header.stamp == stamp; });
  }
  std::vector<ros::WallTime> arrivals()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return arrival_;
  }
  std::vector<M> received()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

private:
  ros::NodeHandle nh_;
  std::mutex mutex_;
  std::vector<M> received_;
  std::vector<ros::WallTime> arrival_;
  // Last member, so it is destroyed first: its callbacks use the members above.
  ros::Subscriber sub_;
};

}  // namespace test
}  // namespace torso_tracker
