// Reliability rostests of the torso_tracker nodelet: bad input, content, time, parameters, lazy
// subscription, a parameter storm from a second process, subscribe cycles and overload. The launch
// files (test/ros/reliability_*.test) choose the cases with --gtest_filter.
//
// Every bad input is checked the same way: the manager survives, /rosout gets an ERROR from the manager
// naming the input topic and the reason, and the next good frame is answered normally.
#include "ros_test_helpers.hpp"
#include "test_images.hpp"

#include <torso_tracker/TorsoTrackerConfig.h>
#include <torso_tracker/ros/msgs.hpp>

#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Bool.h>
#include <std_msgs/UInt64.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <gtest/gtest.h>

#include <boost/any.hpp>

#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <vector>

using torso_tracker::TorsoStamped;
using torso_tracker::TorsoTrackerConfig;
using torso_tracker::test::drawFigure;
using torso_tracker::test::toImageMsg;
namespace enc = sensor_msgs::image_encodings;

namespace
{
using torso_tracker::test::Collector;
using torso_tracker::test::kTimeout;
using torso_tracker::test::waitFor;
const std::string kInput = "/silhouette";
const std::string kManager = "/manager";

// /rosout messages of the nodelet manager.
class RosoutWatch
{
public:
  RosoutWatch()
  {
    sub_ = nh_.subscribe<rosgraph_msgs::Log>("/rosout", 1000, [this](const rosgraph_msgs::LogConstPtr& m) {
      if (m->name != kManager)
        return;
      std::lock_guard<std::mutex> lock(mutex_);
      logs_.push_back(*m);
    });
  }
  size_t mark()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return logs_.size();
  }
  /// Index of the first message from `from` on of `level` containing every string of `parts`, or -1.
  long findFrom(size_t from, uint8_t level, const std::vector<std::string>& parts)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = from; i < logs_.size(); ++i)
    {
      if (logs_[i].level != level)
        continue;
      bool all = true;
      for (const std::string& p : parts)
        all = all && logs_[i].msg.find(p) != std::string::npos;
      if (all)
        return static_cast<long>(i);
    }
    return -1;
  }
  size_t countFrom(size_t from, uint8_t level, const std::string& part)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    size_t n = 0;
    for (size_t i = from; i < logs_.size(); ++i)
      n += logs_[i].level == level && logs_[i].msg.find(part) != std::string::npos;
    return n;
  }

private:
  ros::NodeHandle nh_;
  std::mutex mutex_;
  std::vector<rosgraph_msgs::Log> logs_;
  // Last member, so it is destroyed first: its callbacks use the members above.
  ros::Subscriber sub_;
};

/// Nodes subscribed to `topic` according to the master (getSystemState).
std::vector<std::string> masterSubscribers(const std::string& topic)
{
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  std::vector<std::string> nodes;
  if (!ros::master::execute("getSystemState", args, result, payload, true))
    return nodes;
  XmlRpc::XmlRpcValue& subs = payload[1];
  for (int i = 0; i < subs.size(); ++i)
    if (static_cast<std::string>(subs[i][0]) == topic)
      for (int j = 0; j < subs[i][1].size(); ++j)
        nodes.push_back(static_cast<std::string>(subs[i][1][j]));
  return nodes;
}

bool managerSubscribes(const std::string& topic)
{
  const std::vector<std::string> nodes = masterSubscribers(topic);
  return std::find(nodes.begin(), nodes.end(), kManager) != nodes.end();
}

bool managerAlive()
{
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = kManager;
  return ros::master::execute("lookupNode", args, result, payload, false) && static_cast<int>(result[0]) == 1;
}

bool setParam(const std::string& node, const std::string& name, const boost::any& value,
              dynamic_reconfigure::Config* applied = nullptr)
{
  dynamic_reconfigure::Reconfigure srv;
  if (value.type() == typeid(double))
  {
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = boost::any_cast<double>(value);
    srv.request.config.doubles.push_back(p);
  }
  else if (value.type() == typeid(int))
  {
    dynamic_reconfigure::IntParameter p;
    p.name = name;
    p.value = boost::any_cast<int>(value);
    srv.request.config.ints.push_back(p);
  }
  else if (value.type() == typeid(bool))
  {
    dynamic_reconfigure::BoolParameter p;
    p.name = name;
    p.value = boost::any_cast<bool>(value);
    srv.request.config.bools.push_back(p);
  }
  else
  {
    return false;
  }
  const std::string service = node + "/set_parameters";
  if (!ros::service::waitForService(service, ros::Duration(10.0)) || !ros::service::call(service, srv))
    return false;
  if (applied)
    *applied = srv.response.config;
  return true;
}

class ReliabilityTest : public testing::Test
{
protected:
  void SetUp() override
  {
    image_pub_ = nh_.advertise<sensor_msgs::Image>(kInput, 100);
    eager_pub_ = nh_.advertise<sensor_msgs::Image>("/eager/image", 10);
  }

  bool waitForNodelet()
  {
    return waitFor([this] { return image_pub_.getNumSubscribers() > 0; });
  }

  void uniqueStamp(sensor_msgs::Image* image)
  {
    image->header.stamp += ros::Duration(0, next_nsec_++);
  }

  // Republishes `image` (unique stamps unless keep_stamp) until one of the copies is answered; `image` gets
  // the answered stamp. Big images are resent less often (they take longer), so no backlog builds up.
  bool sendAndReceive(ros::Publisher& pub, sensor_msgs::Image* image, Collector<TorsoStamped>* torso,
                      TorsoStamped* answer, bool keep_stamp = false)
  {
    const double pixels = static_cast<double>(image->width) * image->height;
    const ros::WallDuration period(std::max(1.0, pixels / 1e6));
    const ros::WallTime deadline = ros::WallTime::now() + std::max(kTimeout, period * 3.0);
    std::vector<ros::Time> sent;
    while (ros::WallTime::now() < deadline)
    {
      if (!keep_stamp)
        uniqueStamp(image);
      sent.push_back(image->header.stamp);
      pub.publish(*image);
      const bool ok = waitFor(
          [&] {
            for (const ros::Time& s : sent)
              if (torso->find(s, answer))
                return true;
            return false;
          },
          period);
      if (ok)
      {
        image->header.stamp = answer->header.stamp;
        return true;
      }
    }
    return false;
  }
  bool sendAndReceive(sensor_msgs::Image* image, Collector<TorsoStamped>* torso, TorsoStamped* answer)
  {
    return sendAndReceive(image_pub_, image, torso, answer);
  }

  sensor_msgs::Image good(double stamp)
  {
    sensor_msgs::Image image = toImageMsg(drawFigure(), enc::MONO8);
    image.header.stamp.fromSec(stamp);
    image.header.frame_id = "cam";
    return image;
  }

  // A good frame is answered normally: same header, a segmented figure, a box inside the image.
  void expectGoodFrameAnswered(Collector<TorsoStamped>* torso, const std::string& after)
  {
    sensor_msgs::Image image = good(stamp_ += 1.0);
    TorsoStamped answer;
    ASSERT_TRUE(sendAndReceive(&image, torso, &answer)) << "no answer to a good frame after " << after;
    EXPECT_EQ(answer.header.stamp, image.header.stamp) << after;
    EXPECT_EQ(answer.header.frame_id, image.header.frame_id) << after;
    EXPECT_FALSE(answer.segments.empty()) << "good figure not segmented after " << after;
    EXPECT_GT(answer.box.width, 0u) << "no torso box after " << after;
    EXPECT_LE(answer.box.x_offset + answer.box.width, image.width) << after;
    EXPECT_LE(answer.box.y_offset + answer.box.height, image.height) << after;
    EXPECT_TRUE(managerAlive()) << after;
  }

  // Sends `bad` (unique stamps) until the manager logs an ERROR naming the input topic and `reason`;
  // it must never be answered; then a good frame must be.
  void expectRefused(sensor_msgs::Image bad, const std::string& reason, const std::string& what)
  {
    SCOPED_TRACE(what);
    Collector<TorsoStamped> torso("/torso");
    ASSERT_TRUE(waitForNodelet());
    const size_t from = rosout_.mark();
    std::vector<ros::Time> sent;
    bool logged = false;
    const ros::WallTime deadline = ros::WallTime::now() + kTimeout;
    while (!logged && ros::WallTime::now() < deadline)
    {
      uniqueStamp(&bad);
      sent.push_back(bad.header.stamp);
      image_pub_.publish(bad);
      // The error is throttled to one per second (for all drops together): wait up to a bit more.
      logged = waitFor([&] { return rosout_.findFrom(from, rosgraph_msgs::Log::ERROR, {kInput, reason}) >= 0; },
                       ros::WallDuration(1.3));
    }
    EXPECT_TRUE(logged) << "no ERROR on /rosout naming " << kInput << " and '" << reason << "' for " << what;
    expectGoodFrameAnswered(&torso, what);
    for (const ros::Time& s : sent)
      EXPECT_FALSE(torso.find(s)) << what << " was answered";
  }

  // Sends `image` (unique stamps) until answered; the answer must be sane.
  void expectProcessed(sensor_msgs::Image image, const std::string& what, TorsoStamped* out = nullptr)
  {
    SCOPED_TRACE(what);
    Collector<TorsoStamped> torso("/torso");
    ASSERT_TRUE(waitForNodelet());
    TorsoStamped answer;
    ASSERT_TRUE(sendAndReceive(&image, &torso, &answer)) << what << " was not answered";
    EXPECT_EQ(answer.header.frame_id, image.header.frame_id);
    EXPECT_GE(answer.confidence, 0.f);
    EXPECT_LE(answer.confidence, 1.f);
    EXPECT_LE(answer.box.x_offset + answer.box.width, image.width);
    EXPECT_LE(answer.box.y_offset + answer.box.height, image.height);
    EXPECT_GE(answer.torso_segment, -1);
    EXPECT_LT(answer.torso_segment, static_cast<int>(answer.segments.size()));
    if (out)
      *out = answer;
    expectGoodFrameAnswered(&torso, what);
  }

  ros::NodeHandle nh_;
  ros::Publisher image_pub_, eager_pub_;
  RosoutWatch rosout_;
  static int32_t next_nsec_;
  static double stamp_;
};
int32_t ReliabilityTest::next_nsec_ = 1;
double ReliabilityTest::stamp_ = 1000.0;

// ---- lazy subscription (runs first: nobody listens to an output yet) -------------------------------

TEST_F(ReliabilityTest, LazyInputFollowsOutputsInMasterState)
{
  // The eager instance (~lazy false) subscribes its input without any output subscriber.
  EXPECT_TRUE(waitFor([] { return managerSubscribes("/eager/image"); }))
      << "~lazy false: /eager/image not subscribed by " << kManager;
  EXPECT_FALSE(managerSubscribes(kInput)) << "lazy: subscribed to " << kInput << " with nobody on the outputs";
  for (int cycle = 0; cycle < 3; ++cycle)
  {
    {
      Collector<sensor_msgs::Image> debug("/debug_image");
      EXPECT_TRUE(waitFor([] { return managerSubscribes(kInput); })) << "no input after /debug_image subscriber";
    }
    EXPECT_TRUE(waitFor([] { return !managerSubscribes(kInput); })) << "input kept after /debug_image left";
    {
      Collector<TorsoStamped> torso("/torso");
      EXPECT_TRUE(waitFor([] { return managerSubscribes(kInput); })) << "no input after /torso subscriber";
    }
    EXPECT_TRUE(waitFor([] { return !managerSubscribes(kInput); })) << "input kept after /torso left";
  }
  EXPECT_TRUE(managerSubscribes("/eager/image")) << "~lazy false instance unsubscribed";
}

// ---- encodings -------------------------------------------------------------------------------------

TEST_F(ReliabilityTest, EveryUnsupportedEncodingIsRefused)
{
  // Every constant of sensor_msgs/image_encodings.h (this Debian version) that imageToMask does not take.
  const std::vector<std::string> all = {
      "rgb8",   "rgba8",  "rgb16",  "rgba16", "bgr8",   "bgra8",  "bgr16",  "bgra16", "mono8",  "mono16",
      "8UC1",   "8UC2",   "8UC3",   "8UC4",   "8SC1",   "8SC2",   "8SC3",   "8SC4",   "16UC1",  "16UC2",
      "16UC3",  "16UC4",  "16SC1",  "16SC2",  "16SC3",  "16SC4",  "32SC1",  "32SC2",  "32SC3",  "32SC4",
      "32FC1",  "32FC2",  "32FC3",  "32FC4",  "64FC1",  "64FC2",  "64FC3",  "64FC4",  "bayer_rggb8",
      "bayer_bggr8", "bayer_gbrg8", "bayer_grbg8", "bayer_rggb16", "bayer_bggr16", "bayer_gbrg16",
      "bayer_grbg16", "yuv422", "made-up-encoding"};
  const std::vector<std::string>& supported = torso_tracker::test::supportedEncodings();
  int tried = 0;
  for (const std::string& e : all)
  {
    if (std::find(supported.begin(), supported.end(), e) != supported.end())
      continue;
    sensor_msgs::Image image = good(stamp_ += 1.0);
    image.encoding = e;  // the bytes of a mono8 figure: any size is fine, the encoding decides
    expectRefused(image, "unsupported encoding '" + e + "'", "encoding " + e);
    ++tried;
  }
  EXPECT_EQ(tried, 40);  // 47 constants - 8 supported + the made-up one
}

TEST_F(ReliabilityTest, ErrorsAreThrottled)
{
  Collector<TorsoStamped> torso("/torso");
  ASSERT_TRUE(waitForNodelet());
  const size_t from = rosout_.mark();
  sensor_msgs::Image bad = good(stamp_ += 1.0);
  bad.encoding = "32FC1";
  const ros::WallTime start = ros::WallTime::now();
  int sent = 0;
  while (ros::WallTime::now() - start < ros::WallDuration(2.0))
  {
    uniqueStamp(&bad);
    image_pub_.publish(bad);
    ++sent;
    ros::WallDuration(0.01).sleep();
  }
  expectGoodFrameAnswered(&torso, "a burst of bad frames");  // also makes sure the burst was handled
  const size_t errors = rosout_.countFrom(from, rosgraph_msgs::Log::ERROR, "unsupported encoding");
  EXPECT_GE(errors, 1u);
  EXPECT_LE(errors, 4u) << sent << " bad frames in 2 s gave " << errors << " errors: not throttled";
  RecordProperty("bad_frames", sent);
  RecordProperty("errors_logged", static_cast<int>(errors));
}

// ---- malformed messages ----------------------------------------------------------------------------

TEST_F(ReliabilityTest, MalformedImagesAreRefused)
{
  sensor_msgs::Image image = good(stamp_ += 1.0);
  image.data.resize(image.data.size() / 2);
  expectRefused(image, "data size", "data shorter than step*height");

  image = good(stamp_ += 1.0);
  image.data.push_back(0);
  expectRefused(image, "data size", "data longer than step*height");

  image = toImageMsg(drawFigure(), enc::BGR8);
  image.step = image.width;  // one byte per pixel for a 3-byte encoding
  expectRefused(image, "step", "step < width*3 (bgr8)");

  image = good(stamp_ += 1.0);
  image.step = image.width - 1;
  image.data.resize(static_cast<size_t>(image.step) * image.height);
  expectRefused(image, "step", "step < width (mono8)");

  image = toImageMsg(drawFigure(), enc::MONO16);
  image.step += 1;
  image.data.resize(static_cast<size_t>(image.step) * image.height);
  expectRefused(image, "step", "odd step for mono16");

  image = good(stamp_ += 1.0);
  image.width = 0;
  expectRefused(image, "empty image", "zero width");
  image = good(stamp_ += 1.0);
  image.height = 0;
  expectRefused(image, "empty image", "zero height");
  image = good(stamp_ += 1.0);
  image.width = image.height = image.step = 0;
  image.data.clear();
  expectRefused(image, "empty image", "0x0, no data");

  // Huge claimed sizes with tiny data: refused by the limit, nothing allocated.
  image = good(stamp_ += 1.0);
  image.width = image.height = 4000000000u;
  image.step = 4000000000u;
  expectRefused(image, "size limit", "4e9 x 4e9 claimed");
  image = good(stamp_ += 1.0);
  image.step = 0xFFFFFFFFu;
  expectRefused(image, "data size", "step 2^32-1");
}

TEST_F(ReliabilityTest, ExtremeSizesAreProcessedOrRefusedByTheLimit)
{
  auto sized = [this](int w, int h, bool figure) {
    cv::Mat m = figure ? drawFigure(w, h) : cv::Mat(cv::Mat::zeros(h, w, CV_8UC1));
    sensor_msgs::Image image = toImageMsg(m, enc::MONO8);
    image.header.stamp.fromSec(stamp_ += 1.0);
    image.header.frame_id = "cam";
    return image;
  };
  expectProcessed(sized(1, 1, false), "1x1 black");
  {
    sensor_msgs::Image one = sized(1, 1, false);
    one.data[0] = 255;
    expectProcessed(one, "1x1 white");
  }
  expectProcessed(sized(8192, 1, false), "8192x1 (the side limit)");
  expectRefused(sized(10000, 1, false), "size limit", "10000x1");
  expectRefused(sized(1, 10000, false), "size limit", "1x10000");
  expectProcessed(sized(4000, 3000, true), "4000x3000 figure (12 Mpx)");
  expectProcessed(sized(5000, 5000, true), "5000x5000 figure (25 Mpx, the pixel limit)");
  expectRefused(sized(5001, 5000, false), "size limit", "5001x5000 (over 25 Mpx)");
  expectRefused(sized(8193, 16, false), "size limit", "8193x16 (over the side limit)");
}

// ---- content ---------------------------------------------------------------------------------------

TEST_F(ReliabilityTest, HardContentIsProcessed)
{
  const int w = 160, h = 120;
  auto msg = [this](const cv::Mat& m, const std::string& e = enc::MONO8) {
    sensor_msgs::Image image = toImageMsg(m, e);
    image.header.stamp.fromSec(stamp_ += 1.0);
    image.header.frame_id = "cam";
    return image;
  };
  TorsoStamped answer;
  expectProcessed(msg(cv::Mat::zeros(h, w, CV_8UC1)), "all black", &answer);
  EXPECT_EQ(answer.box.width, 0u);
  EXPECT_EQ(answer.confidence, 0.f);
  expectProcessed(msg(cv::Mat(h, w, CV_8UC1, cv::Scalar(255))), "all white");
  expectProcessed(msg(cv::Mat(h, w, CV_8UC1, cv::Scalar(255)), enc::BGR8), "all white bgr8");
  expectProcessed(msg(cv::Mat(h, w, CV_8UC1, cv::Scalar(255)), enc::MONO16), "all white mono16");
  cv::Mat checker(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      checker.at<uint8_t>(y, x) = ((x + y) % 2) * 255;
  expectProcessed(msg(checker), "1-px checkerboard");
  cv::Mat checker4(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      checker4.at<uint8_t>(y, x) = ((x / 4 + y / 4) % 2) * 255;
  expectProcessed(msg(checker4), "4-px checkerboard");
  std::mt19937 rng(7);
  for (int i = 0; i < 5; ++i)
  {
    cv::Mat noise(h, w, CV_8UC1);
    cv::randu(noise, 0, 256);
    expectProcessed(msg(noise), "uniform noise " + std::to_string(i));
    cv::Mat binary = noise > 127;
    expectProcessed(msg(binary), "binary noise " + std::to_string(i));
  }
  cv::Mat border = drawFigure(w, h);
  cv::rectangle(border, cv::Rect(0, 0, w, h), 255, 3);  // a frame touching all four borders, joined to the figure
  cv::line(border, {w / 2, 0}, {w / 2, 10}, 255, 5);
  expectProcessed(msg(border), "figure touching every border");
  cv::Mat big = drawFigure(w, h);
  cv::resize(drawFigure(w, h)(cv::Rect(w / 2 - 36, 8, 72, 108)), big, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
  expectProcessed(msg(big), "figure cropped to the frame (touches top/bottom/sides)");
  cv::Mat blobs = cv::Mat::zeros(h, w, CV_8UC1);
  for (int y = 3; y < h; y += 7)
    for (int x = 3; x < w; x += 7)
      cv::circle(blobs, {x, y}, 2, 255, cv::FILLED);
  expectProcessed(msg(blobs), "many small blobs");
  cv::Mat blobs_and_figure = drawFigure(w, h) | blobs;
  expectProcessed(msg(blobs_and_figure), "figure among many small blobs");
  cv::Mat fill(h, w, CV_8UC1, cv::Scalar(255));
  cv::rectangle(fill, cv::Rect(0, 0, 20, 20), 0, cv::FILLED);
  cv::rectangle(fill, cv::Rect(w - 20, 0, 20, 20), 0, cv::FILLED);
  expectProcessed(msg(fill), "figure filling the frame");
}

// ---- time ------------------------------------------------------------------------------------------

TEST_F(ReliabilityTest, OddStampsAndFrames)
{
  Collector<TorsoStamped> torso("/torso");
  ASSERT_TRUE(waitForNodelet());
  TorsoStamped answer;
  sensor_msgs::Image image = good(5000.0);
  ASSERT_TRUE(sendAndReceive(image_pub_, &image, &torso, &answer, true));

  // Backwards: answered, and the manager warns about the reset.
  const size_t from = rosout_.mark();
  image = good(10.0);
  ASSERT_TRUE(sendAndReceive(image_pub_, &image, &torso, &answer, true)) << "backwards stamp not answered";
  EXPECT_FALSE(answer.segments.empty());
  EXPECT_TRUE(waitFor([&] {
    return rosout_.findFrom(from, rosgraph_msgs::Log::WARN, {"time went backwards", kInput}) >= 0;
  })) << "no warning about the backwards stamp";

  // Equal stamps: both frames answered.
  image = good(20.0);
  ASSERT_TRUE(sendAndReceive(image_pub_, &image, &torso, &answer, true));
  image_pub_.publish(image);
  EXPECT_TRUE(waitFor([&] { return torso.count(image.header.stamp) >= 2; })) << "second equal stamp not answered";

  // Zero stamp (backwards from 20 s) and an empty frame_id: answered with the same header.
  image = good(0.0);
  image.header.stamp = ros::Time(0, 0);
  ASSERT_TRUE(sendAndReceive(image_pub_, &image, &torso, &answer, true)) << "zero stamp not answered";
  EXPECT_EQ(answer.header.stamp, ros::Time(0, 0));
  image_pub_.publish(image);  // zero again
  EXPECT_TRUE(waitFor([&] { return torso.count(ros::Time(0, 0)) >= 2; }));
  image = good(30.0);
  image.header.frame_id.clear();
  ASSERT_TRUE(sendAndReceive(image_pub_, &image, &torso, &answer, true)) << "empty frame_id not answered";
  EXPECT_EQ(answer.header.frame_id, "");
  EXPECT_FALSE(answer.segments.empty());
  stamp_ = std::max(stamp_, 5001.0);
  expectGoodFrameAnswered(&torso, "odd stamps");
}

// ---- parameters ------------------------------------------------------------------------------------

TEST_F(ReliabilityTest, EveryParameterAtMinAndMax)
{
  Collector<TorsoStamped> torso("/torso");
  ASSERT_TRUE(waitForNodelet());
  const TorsoTrackerConfig min = TorsoTrackerConfig::__getMin__();
  const TorsoTrackerConfig max = TorsoTrackerConfig::__getMax__();
  const TorsoTrackerConfig def = TorsoTrackerConfig::__getDefault__();
  int checked = 0;
  for (const auto& desc : TorsoTrackerConfig::__getParamDescriptions__())
  {
    boost::any lo, hi, dv;
    desc->getValue(min, lo);
    desc->getValue(max, hi);
    desc->getValue(def, dv);
    for (const auto& [label, value] : {std::make_pair("min", lo), std::make_pair("max", hi)})
    {
      const std::string what = desc->name + " at " + label;
      SCOPED_TRACE(what);
      ASSERT_TRUE(setParam("/torso_tracker", desc->name, value)) << "set_parameters failed for " << what;
      sensor_msgs::Image image = good(stamp_ += 1.0);
      TorsoStamped answer;
      ASSERT_TRUE(sendAndReceive(&image, &torso, &answer)) << "no answer with " << what;
      EXPECT_GE(answer.confidence, 0.f);
      EXPECT_LE(answer.confidence, 1.f);
      EXPECT_LE(answer.box.x_offset + answer.box.width, image.width);
      EXPECT_TRUE(managerAlive());
      ++checked;
    }
    ASSERT_TRUE(setParam("/torso_tracker", desc->name, dv));
  }
  EXPECT_EQ(checked, 2 * static_cast<int>(TorsoTrackerConfig::__getParamDescriptions__().size()));
  expectGoodFrameAnswered(&torso, "every parameter at min and max");
}

// ---- storm: parameters at 100 Hz from a second process while frames stream --------------------------

TEST_F(ReliabilityTest, ParameterStormWhileStreamingAndResubscribing)
{
  std::atomic<uint64_t> storm_calls{0};
  ros::Subscriber count_sub = nh_.subscribe<std_msgs::UInt64>(
      "/storm/count", 10, [&](const std_msgs::UInt64ConstPtr& m) { storm_calls = m->data; });
  ros::Publisher control = nh_.advertise<std_msgs::Bool>("/storm/enable", 1, true);
  Collector<TorsoStamped> eager("/eager/torso");
  std::unique_ptr<Collector<TorsoStamped>> torso(new Collector<TorsoStamped>("/torso"));
  ASSERT_TRUE(waitForNodelet());
  ASSERT_TRUE(waitFor([&] { return eager_pub_.getNumSubscribers() > 0; }));

  std_msgs::Bool on;
  on.data = true;
  control.publish(on);
  ASSERT_TRUE(waitFor([&] { return storm_calls > 0; })) << "the storm node did not start";
  const uint64_t calls0 = storm_calls;
  const ros::WallTime t0 = ros::WallTime::now();
  const double seconds = 15.0;
  sensor_msgs::Image image = good(stamp_ += 1.0);
  sensor_msgs::Image eager_image = good(stamp_ += 1.0);
  uint64_t sent = 0;
  int cycles = 0;
  while (ros::WallTime::now() - t0 < ros::WallDuration(seconds))
  {
    uniqueStamp(&image);
    image_pub_.publish(image);
    ++sent;
    if (sent % 20 == 0)
    {
      uniqueStamp(&eager_image);
      eager_pub_.publish(eager_image);
    }
    if (sent % 200 == 0)  // unsubscribe / resubscribe cycle of the lazy instance's outputs
    {
      torso.reset();
      EXPECT_TRUE(waitFor([] { return !managerSubscribes(kInput); }, ros::WallDuration(10.0)));
      torso.reset(new Collector<TorsoStamped>("/torso"));
      Collector<sensor_msgs::Image> debug("/debug_image");
      EXPECT_TRUE(waitFor([this] { return image_pub_.getNumSubscribers() > 0; }, ros::WallDuration(10.0)));
      ++cycles;
    }
    ros::WallDuration(0.0005).sleep();  // yield; publishing is still far faster than processing
  }
  const double elapsed = (ros::WallTime::now() - t0).toSec();
  const uint64_t calls = storm_calls - calls0;
  std_msgs::Bool off;
  control.publish(off);
  EXPECT_TRUE(managerAlive());
  const double rate = calls / elapsed;
  RecordProperty("frames_sent", static_cast<int>(sent));
  RecordProperty("storm_calls", static_cast<int>(calls));
  RecordProperty("resubscribe_cycles", cycles);
  std::printf("storm: %lu parameter sets in %.1f s (%.0f Hz), %lu frames sent, %d resubscribe cycles, "
              "%zu answers (lazy instance, last subscription), %zu answers (eager instance)\n",
              static_cast<unsigned long>(calls), elapsed, rate, static_cast<unsigned long>(sent), cycles,
              torso->size(), eager.size());
  // A count, not a rate: one set_parameters round trip is ~28 ms on a loaded 2-core machine (the server writes
  // every parameter back to the master), so a rate floor measured the machine, not the nodelet.
  EXPECT_GE(calls, 200u) << "the storm made only " << calls << " parameter sets (" << rate << " Hz): too few to test";
  EXPECT_GE(cycles, 3);
  EXPECT_GT(eager.size(), 0u) << "the other nodelet stopped answering during the storm";

  // Back to the defaults; the lazy and the eager instances answer good frames normally.
  ros::WallDuration(0.2).sleep();  // let the last in-flight storm call land (it is not acknowledged to us)
  const TorsoTrackerConfig def = TorsoTrackerConfig::__getDefault__();
  for (const auto& desc : TorsoTrackerConfig::__getParamDescriptions__())
  {
    boost::any dv;
    desc->getValue(def, dv);
    ASSERT_TRUE(setParam("/torso_tracker", desc->name, dv));
  }
  expectGoodFrameAnswered(torso.get(), "the parameter storm");
  TorsoStamped answer;
  eager_image = good(stamp_ += 1.0);
  EXPECT_TRUE(sendAndReceive(eager_pub_, &eager_image, &eager, &answer)) << "the eager instance stopped answering";
  EXPECT_FALSE(answer.segments.empty());
}

// ---- overload: input faster than processing (queue_size 1) -----------------------------------------

TEST_F(ReliabilityTest, OverloadKeepsTheQueueBoundedAndRecovers)
{
  Collector<TorsoStamped> torso("/torso");
  ASSERT_TRUE(waitForNodelet());
  // 640x480 frames: several ms each, while publishing one takes well under 1 ms.
  auto frame = [this](double stamp) {
    sensor_msgs::Image image = toImageMsg(drawFigure(640, 480), enc::MONO8);
    image.header.stamp.fromSec(stamp);
    image.header.frame_id = "cam";
    return image;
  };
  auto latency = [&](double stamp) {
    sensor_msgs::Image image = frame(stamp);
    TorsoStamped answer;
    const ros::WallTime sent = ros::WallTime::now();
    image_pub_.publish(image);
    ros::WallTime when;
    if (!waitFor([&] { return torso.find(image.header.stamp, &answer, &when); }))
      return -1.0;
    return (when - sent).toSec();
  };
  TorsoStamped answer;
  sensor_msgs::Image warm = frame(stamp_ += 1.0);
  ASSERT_TRUE(sendAndReceive(&warm, &torso, &answer));
  std::vector<double> before;
  for (int i = 0; i < 5; ++i)
    before.push_back(latency(stamp_ += 1.0));
  std::sort(before.begin(), before.end());
  ASSERT_GT(before[2], 0.0);

  const size_t answered_before = torso.size();
  const int burst = 600;
  std::vector<ros::Time> stamps;
  const ros::WallTime t0 = ros::WallTime::now();
  for (int i = 0; i < burst; ++i)
  {
    sensor_msgs::Image image = frame(stamp_ += 0.001);
    stamps.push_back(image.header.stamp);
    image_pub_.publish(image);
    ros::WallDuration(0.0002).sleep();
  }
  const ros::WallTime burst_end = ros::WallTime::now();
  // The latest frame is processed.
  ros::WallTime last_when;
  ASSERT_TRUE(waitFor([&] { return torso.find(stamps.back(), nullptr, &last_when); }))
      << "the last frame of the burst was never processed";
  // Then until the nodelet goes quiet: what it skipped is never answered, however long we wait.
  for (size_t last = 0; last != torso.size();)
  {
    last = torso.size();
    ros::WallDuration(1.0).sleep();
  }
  const size_t processed = torso.size() - answered_before;
  // Answers that reached this process after the burst ended: printed, not asserted (it counts arrivals here, so
  // it measured this process's share of the CPU: 104 in one run on a loaded machine).
  size_t after_end = 0;
  for (const ros::WallTime& a : torso.arrivals())
    after_end += a > burst_end;
  std::vector<double> after;
  for (int i = 0; i < 5; ++i)
    after.push_back(latency(stamp_ += 1.0));
  std::sort(after.begin(), after.end());
  std::printf("overload: %d frames in %.2f s (%.0f Hz), %zu processed, %zu answered after the burst ended "
              "(last %.3f s after), median latency before %.4f s, after %.4f s\n",
              burst, (burst_end - t0).toSec(), burst / (burst_end - t0).toSec(), processed, after_end,
              (last_when - burst_end).toSec(), before[2], after[2]);
  RecordProperty("burst_frames", burst);
  RecordProperty("processed", static_cast<int>(processed));
  RecordProperty("answered_after_burst", static_cast<int>(after_end));
  // Bounded queue, counted by what the nodelet did: an unbounded queue answers every frame of the burst in the
  // end (we waited until it went quiet); with queue_size 1 the frames it skipped stay unanswered.
  EXPECT_LT(processed, static_cast<size_t>(burst)) << "not an overload, or the input queue is not bounded: every "
                                                   << "frame of the burst was processed";
  ASSERT_GT(after[2], 0.0);
  EXPECT_LT(after[2], std::max(3.0 * before[2], before[2] + 0.1)) << "latency did not recover";
  expectGoodFrameAnswered(&torso, "the overload burst");
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "reliability_nodelet");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
