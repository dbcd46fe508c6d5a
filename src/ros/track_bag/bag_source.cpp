#include "source.hpp"

#include "bag_guard.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <set>

namespace torso_tracker
{
namespace track_bag
{
namespace
{
// A bag topic of sensor_msgs/Image, each message read through BagMessageReader (bag_guard.hpp).
class BagSource : public Source
{
public:
  // Returns an empty string or the error; checks the topic and its type.
  std::string open(const std::string& path, const std::string& topic)
  {
    path_ = path;
    topic_ = topic;
    reader_ = BagMessageReader(path, topic);
    const std::string error = openInputBag(path, &bag_);
    if (!error.empty())
      return error;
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
    const rosbag::MessageInstance& m = *it_;
    frame->receive_time = m.getTime();
    frame->image = reader_.read<sensor_msgs::Image>(m, index_++);  // throws "cannot read message N ..."
    frame->skipped.clear();
    ++it_;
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
  BagMessageReader reader_{std::string(), std::string()};  // set by open()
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
