#include "source.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cstdio>
#include <set>
#include <stdexcept>

namespace torso_tracker
{
namespace track_bag
{
namespace
{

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

}  // namespace

std::unique_ptr<Source> openBagSource(const std::string& path, const std::string& topic, std::string* error)
{
  auto bag = std::make_unique<BagSource>();
  *error = bag->open(path, topic);
  return bag;
}

}  // namespace track_bag
}  // namespace torso_tracker
