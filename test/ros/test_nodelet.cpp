// rostest: the nodelet in a manager, driven through its real topics.
#include "ros_test_helpers.hpp"
#include "test_images.hpp"

#include <torso_tracker/ros/msgs.hpp>

#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <mutex>
#include <vector>

using torso_tracker::TorsoArray;
using torso_tracker::TorsoStamped;
using torso_tracker::test::drawFigure;
using torso_tracker::test::supportedEncodings;
using torso_tracker::test::toImageMsg;
namespace enc = sensor_msgs::image_encodings;

namespace
{
using torso_tracker::test::Collector;
using torso_tracker::test::kTimeout;
using torso_tracker::test::waitFor;

class NodeletTest : public testing::Test
{
protected:
  void SetUp() override
  {
    image_pub_ = nh_.advertise<sensor_msgs::Image>("/silhouette", 100);
  }

  // The nodelet is lazy: it subscribes once an output has a subscriber.
  bool waitForNodelet()
  {
    return waitFor([this] { return image_pub_.getNumSubscribers() > 0; });
  }

  // Makes the stamp unique (a few ns later) so that answers can be told apart.
  void uniqueStamp(sensor_msgs::Image* image)
  {
    image->header.stamp += ros::Duration(0, next_nsec_++);
  }

  // Republishes `image` (a unique stamp each time) until the answer arrives, so connection set-up cannot lose it.
  // `image` gets the stamp that was answered.
  bool sendAndReceive(sensor_msgs::Image* image, Collector<TorsoStamped>* torso, TorsoStamped* answer)
  {
    const ros::WallTime deadline = ros::WallTime::now() + kTimeout;
    while (ros::WallTime::now() < deadline)
    {
      uniqueStamp(image);
      image_pub_.publish(*image);
      if (waitFor([&] { return torso->find(image->header.stamp, answer); }, ros::WallDuration(0.5)))
        return true;
    }
    return false;
  }

  sensor_msgs::Image figure(const std::string& encoding, double stamp)
  {
    sensor_msgs::Image image = toImageMsg(drawFigure(), encoding);
    image.header.stamp.fromSec(stamp);
    image.header.frame_id = "cam_" + encoding;
    return image;
  }

  ros::NodeHandle nh_;
  ros::Publisher image_pub_;
  static int32_t next_nsec_;
};
int32_t NodeletTest::next_nsec_ = 1;

}  // namespace

// Runs first (gtest keeps declaration order): nothing subscribes an output yet.
TEST_F(NodeletTest, LazySubscriptionFollowsTheOutputs)
{
  ros::WallDuration(1.0).sleep();
  EXPECT_EQ(image_pub_.getNumSubscribers(), 0u) << "subscribed to the input with no output subscriber";
  {
    Collector<TorsoStamped> torso("/torso");
    EXPECT_TRUE(waitForNodelet()) << "did not subscribe when /torso got a subscriber";
  }
  EXPECT_TRUE(waitFor([this] { return image_pub_.getNumSubscribers() == 0; }))
      << "still subscribed after the last /torso subscriber left";
  {
    Collector<sensor_msgs::Image> debug("/debug_image");
    EXPECT_TRUE(waitForNodelet()) << "did not subscribe when /debug_image got a subscriber";
  }
  EXPECT_TRUE(waitFor([this] { return image_pub_.getNumSubscribers() == 0; }));
  {
    Collector<TorsoArray> torsos("/torsos");
    EXPECT_TRUE(waitForNodelet()) << "did not subscribe when /torsos got a subscriber";
  }
  EXPECT_TRUE(waitFor([this] { return image_pub_.getNumSubscribers() == 0; }));
}

TEST_F(NodeletTest, EverySupportedEncodingIsAnsweredWithTheInputHeader)
{
  Collector<TorsoStamped> torso("/torso");
  ASSERT_TRUE(waitForNodelet());
  double stamp = 100.0;
  for (const std::string& encoding : supportedEncodings())
  {
    SCOPED_TRACE(encoding);
    sensor_msgs::Image image = figure(encoding, stamp += 0.1);
    TorsoStamped answer;
    ASSERT_TRUE(sendAndReceive(&image, &torso, &answer)) << "no /torso for " << encoding;
    EXPECT_EQ(answer.header.stamp, image.header.stamp);
    EXPECT_EQ(answer.header.frame_id, image.header.frame_id);
    EXPECT_FALSE(answer.segments.empty()) << "the figure was not segmented";
    EXPECT_GE(answer.confidence, 0.f);
    EXPECT_LE(answer.confidence, 1.f);
    EXPECT_GE(answer.torso_segment, -1);
    EXPECT_LT(answer.torso_segment, static_cast<int>(answer.segments.size()));
  }
}

TEST_F(NodeletTest, FrameWithoutFigureIsAnsweredWithAnEmptyBox)
{
  Collector<TorsoStamped> torso("/torso");
  ASSERT_TRUE(waitForNodelet());
  sensor_msgs::Image empty = toImageMsg(cv::Mat::zeros(120, 160, CV_8UC1), enc::MONO8);
  empty.header.stamp.fromSec(200.0);
  TorsoStamped answer;
  ASSERT_TRUE(sendAndReceive(&empty, &torso, &answer));
  EXPECT_EQ(answer.box.width, 0u);
  EXPECT_EQ(answer.box.height, 0u);
  EXPECT_EQ(answer.confidence, 0.f);
  EXPECT_EQ(answer.torso_segment, -1);
}

TEST_F(NodeletTest, BadImagesAreDroppedAndTheNextGoodFrameIsAnswered)
{
  Collector<TorsoStamped> torso("/torso");
  ASSERT_TRUE(waitForNodelet());
  TorsoStamped answer;
  sensor_msgs::Image good = figure(enc::MONO8, 300.0);
  ASSERT_TRUE(sendAndReceive(&good, &torso, &answer));  // connection is up

  std::vector<sensor_msgs::Image> bad;
  for (const std::string& encoding : {enc::TYPE_32FC1, enc::TYPE_64FC1, enc::BAYER_RGGB8, enc::YUV422,
                                     enc::TYPE_8UC3, std::string("made-up")})
  {
    sensor_msgs::Image image = figure(enc::MONO8, 301.0);
    image.encoding = encoding;
    bad.push_back(image);
  }
  sensor_msgs::Image image = figure(enc::MONO8, 301.0);
  image.data.resize(image.data.size() / 2);  // data shorter than step * height
  bad.push_back(image);
  image = figure(enc::BGR8, 301.0);
  image.step = 3;  // step smaller than a row
  bad.push_back(image);
  image = figure(enc::MONO8, 301.0);
  image.width = image.height = image.step = 0;
  image.data.clear();
  bad.push_back(image);
  image = figure(enc::MONO8, 301.0);
  image.width = 100000;  // over the size limit, data far too short
  bad.push_back(image);
  image = figure(enc::MONO16, 301.0);
  image.step += 1;  // odd step for 2-byte pixels
  image.data.resize(static_cast<size_t>(image.step) * image.height);
  bad.push_back(image);

  for (sensor_msgs::Image& b : bad)
  {
    uniqueStamp(&b);
    image_pub_.publish(b);
    ros::WallDuration(0.02).sleep();
  }
  good = figure(enc::MONO8, 302.0);
  ASSERT_TRUE(sendAndReceive(&good, &torso, &answer)) << "the nodelet stopped answering";
  EXPECT_EQ(answer.header.stamp, good.header.stamp);
  for (const sensor_msgs::Image& b : bad)
  {
    TorsoStamped unexpected;
    EXPECT_FALSE(torso.find(b.header.stamp, &unexpected)) << "a bad image (" << b.encoding << ") was answered";
  }
}

TEST_F(NodeletTest, TimeGoingBackwardsStillAnswers)
{
  Collector<TorsoStamped> torso("/torso");
  ASSERT_TRUE(waitForNodelet());
  TorsoStamped answer;
  sensor_msgs::Image late = figure(enc::MONO8, 500.0);
  ASSERT_TRUE(sendAndReceive(&late, &torso, &answer));
  sensor_msgs::Image early = figure(enc::MONO8, 50.0);
  ASSERT_TRUE(sendAndReceive(&early, &torso, &answer));
  EXPECT_LT(answer.header.stamp, ros::Time(51.0));
  EXPECT_FALSE(answer.segments.empty());
}

TEST_F(NodeletTest, DebugImageIsBgr8WithTheInputHeader)
{
  Collector<sensor_msgs::Image> debug("/debug_image");
  ASSERT_TRUE(waitForNodelet());
  // Drawn only while subscribed: resend until the debug connection is up too.
  sensor_msgs::Image image = figure(enc::MONO8, 600.0);
  sensor_msgs::Image drawn;
  bool received = false;
  const ros::WallTime deadline = ros::WallTime::now() + kTimeout;
  while (!received && ros::WallTime::now() < deadline)
  {
    uniqueStamp(&image);
    image_pub_.publish(image);
    received = waitFor([&] { return debug.find(image.header.stamp, &drawn); }, ros::WallDuration(0.5));
  }
  ASSERT_TRUE(received) << "no /debug_image";
  EXPECT_EQ(drawn.encoding, enc::BGR8);
  EXPECT_EQ(drawn.header.stamp, image.header.stamp);
  EXPECT_EQ(drawn.header.frame_id, image.header.frame_id);
  EXPECT_GE(drawn.width, image.width);
  EXPECT_EQ(drawn.data.size(), static_cast<size_t>(drawn.step) * drawn.height);
}

TEST_F(NodeletTest, ReconfiguredThresholdAppliesToTheNextFrame)
{
  Collector<TorsoStamped> torso("/torso");
  ASSERT_TRUE(waitForNodelet());
  // A grey figure (value 150): a figure at threshold 80, background at threshold 200.
  cv::Mat grey = drawFigure() / 255 * 150;
  sensor_msgs::Image image = toImageMsg(grey, enc::MONO8);
  auto setThreshold = [](int threshold) {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::IntParameter p;
    p.name = "threshold";
    p.value = threshold;
    srv.request.config.ints.push_back(p);
    return ros::service::waitForService("/torso_tracker/set_parameters", ros::Duration(10.0)) &&
           ros::service::call("/torso_tracker/set_parameters", srv);
  };
  TorsoStamped answer;
  ASSERT_TRUE(setThreshold(200));
  image.header.stamp.fromSec(700.0);
  ASSERT_TRUE(sendAndReceive(&image, &torso, &answer));
  EXPECT_TRUE(answer.segments.empty()) << "grey 150 is below threshold 200";
  ASSERT_TRUE(setThreshold(80));
  image.header.stamp.fromSec(701.0);
  ASSERT_TRUE(sendAndReceive(&image, &torso, &answer));
  EXPECT_FALSE(answer.segments.empty()) << "grey 150 is above threshold 80";
}

TEST_F(NodeletTest, TwoPeopleGetTwoTracksOnTorsosAndTorsoIsThePrimary)
{
  Collector<TorsoStamped> torso("/torso");
  Collector<TorsoArray> torsos("/torsos");
  ASSERT_TRUE(waitForNodelet());
  cv::Mat two = drawFigure(320, 120, -80);
  cv::bitwise_or(two, drawFigure(320, 120, 80), two);
  sensor_msgs::Image image = toImageMsg(two, enc::MONO8);
  image.header.frame_id = "two_people";
  TorsoStamped answer;
  // A track is published once confirmed (three frames seen); send until the answer has both.
  TorsoArray array;
  for (int i = 0; i < 20 && array.torsos.size() < 2; ++i)
  {
    image.header.stamp.fromSec(800.0 + 0.1 * i);
    ASSERT_TRUE(sendAndReceive(&image, &torso, &answer));
    ASSERT_TRUE(waitFor([&] { return torsos.find(image.header.stamp, &array); }));
  }
  EXPECT_EQ(array.header.frame_id, "two_people");
  EXPECT_EQ(array.header.stamp, image.header.stamp);
  ASSERT_EQ(array.torsos.size(), 2u);
  EXPECT_NE(array.torsos[0].track_id, array.torsos[1].track_id);
  EXPECT_LT(array.torsos[0].track_id, array.torsos[1].track_id);  // oldest first
  float centre[2];
  for (size_t k = 0; k < 2; ++k)
  {
    const auto& t = array.torsos[k];
    EXPECT_EQ(t.state, "tracked");
    EXPECT_GT(t.box.width, 0u);
    EXPECT_FALSE(t.segments.empty());
    centre[k] = t.box.x_offset + t.box.width / 2.f;
  }
  EXPECT_GT(std::abs(centre[0] - centre[1]), 100.f) << "the two boxes are on the two people";
  ASSERT_GE(array.primary, 0);
  ASSERT_LT(array.primary, 2);
  EXPECT_EQ(answer.box, array.torsos[static_cast<size_t>(array.primary)].box);
}

// ~use_colour: the camera image with a silhouette's stamp gives the figures' colours. A camera image that is
// malformed, of another size or of no colour encoding is not used, and the silhouette is answered all the same;
// the camera topic is subscribed only while the silhouettes are.
TEST_F(NodeletTest, ColourImagesThatCannotBeUsedLeaveEverySilhouetteAnswered)
{
  ros::Publisher silhouette_pub = nh_.advertise<sensor_msgs::Image>("/colour_test/silhouette", 100);
  ros::Publisher camera_pub = nh_.advertise<sensor_msgs::Image>("/colour_test/camera", 100);
  {
    Collector<TorsoStamped> torso("/colour_test/torso");
    ASSERT_TRUE(waitFor([&] { return silhouette_pub.getNumSubscribers() > 0 && camera_pub.getNumSubscribers() > 0; }))
        << "the camera topic was not subscribed with the silhouettes";
    std::vector<sensor_msgs::Image> cameras;
    cameras.push_back(figure(enc::BGR8, 400.0));  // usable
    cameras.push_back(figure(enc::BGR8, 400.0));
    cameras.back().data.resize(cameras.back().data.size() / 2);  // data shorter than step * height
    cameras.push_back(figure(enc::BGR8, 400.0));
    cameras.back().step = 3;
    cameras.push_back(figure(enc::TYPE_32FC1, 400.0));  // no colours
    cameras.push_back(toImageMsg(cv::Mat(60, 80, CV_8UC1, cv::Scalar(255)), enc::BGR8));  // another size
    for (sensor_msgs::Image& camera : cameras)
    {
      bool answered = false;
      const ros::WallTime deadline = ros::WallTime::now() + kTimeout;
      while (!answered && ros::WallTime::now() < deadline)
      {
        sensor_msgs::Image silhouette = figure(enc::MONO8, 400.0);
        uniqueStamp(&silhouette);
        camera.header = silhouette.header;
        camera_pub.publish(camera);
        ros::WallDuration(0.01).sleep();
        silhouette_pub.publish(silhouette);
        answered = waitFor([&] { return torso.find(silhouette.header.stamp); }, ros::WallDuration(0.5));
      }
      EXPECT_TRUE(answered) << "no answer with a " << camera.encoding << " " << camera.width << "x" << camera.height
                            << " camera image of " << camera.data.size() << " bytes";
    }
  }
  EXPECT_TRUE(waitFor([&] { return camera_pub.getNumSubscribers() == 0; }))
      << "the camera topic stayed subscribed after the last output subscriber left";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_nodelet");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
