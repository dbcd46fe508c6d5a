// ROS layer without a ROS graph: image input, message conversions, parameters, the frame processor.
#include "test_images.hpp"

#include <torso_tracker/ros/conversions.hpp>
#include <torso_tracker/param_number.hpp>
#include <torso_tracker/ros/frame_processor.hpp>
#include <torso_tracker/ros/image_input.hpp>
#include <torso_tracker/ros/parameters.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include <torso_tracker/SilhouetteParams.h>

#include <boost/any.hpp>

#include <type_traits>

using namespace torso_tracker;
using torso_tracker::test::drawFigure;
using torso_tracker::test::supportedEncodings;
using torso_tracker::test::toImageMsg;
namespace enc = sensor_msgs::image_encodings;

namespace
{
cv::Mat binary(const cv::Mat& mask)
{
  return mask != 0;
}

int differingPixels(const cv::Mat& a, const cv::Mat& b)
{
  cv::Mat diff;
  cv::compare(a, b, diff, cv::CMP_NE);
  return cv::countNonZero(diff);
}

std::string writeTemp(const std::string& name, const std::string& text)
{
  const std::string path = "/tmp/torso_tracker_test_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

// ---- image input ---------------------------------------------------------------------------------

TEST(ImageInput, EverySupportedEncodingGivesTheFigureAsMono8)
{
  const cv::Mat figure = drawFigure();
  for (const std::string& encoding : supportedEncodings())
  {
    SCOPED_TRACE(encoding);
    EXPECT_TRUE(isSupportedEncoding(encoding));
    cv::Mat mask;
    ASSERT_EQ(imageToMask(toImageMsg(figure, encoding), &mask), "");
    ASSERT_EQ(mask.type(), CV_8UC1);
    ASSERT_EQ(mask.size(), figure.size());
    EXPECT_EQ(differingPixels(binary(mask), binary(figure)), 0);
  }
}

TEST(ImageInput, Mono8And8UC1KeepTheirGreyValues)
{
  cv::Mat grey(4, 5, CV_8UC1);
  for (int i = 0; i < 20; ++i)
    grey.at<uint8_t>(i / 5, i % 5) = static_cast<uint8_t>(i * 13);
  for (const std::string& encoding : {enc::MONO8, enc::TYPE_8UC1})
  {
    cv::Mat mask;
    ASSERT_EQ(imageToMask(toImageMsg(grey, encoding), &mask), "");
    EXPECT_EQ(differingPixels(mask, grey), 0) << encoding;
  }
}

TEST(ImageInput, ColourIsFigureInAnyColourChannelButNotAlpha)
{
  const cv::Mat figure = drawFigure();
  for (const std::string& encoding : {enc::BGR8, enc::RGB8, enc::BGRA8, enc::RGBA8})
    for (int channel = 0; channel < 3; ++channel)
    {
      SCOPED_TRACE(encoding + " channel " + std::to_string(channel));
      cv::Mat mask;
      ASSERT_EQ(imageToMask(toImageMsg(figure, encoding, 0, channel), &mask), "");
      EXPECT_EQ(differingPixels(mask, binary(figure)), 0);  // 0/255 and alpha (always 255) ignored
    }
}

TEST(ImageInput, SixteenBitNonZeroIsFigureInEitherByteOrder)
{
  cv::Mat low = cv::Mat::zeros(3, 3, CV_8UC1);
  low.at<uint8_t>(1, 1) = 1;  // 257 as 16 bit: both bytes non-zero
  for (const std::string& encoding : {enc::MONO16, enc::TYPE_16UC1})
    for (bool big_endian : {false, true})
    {
      cv::Mat mask;
      ASSERT_EQ(imageToMask(toImageMsg(low, encoding, 0, 1, big_endian), &mask), "");
      EXPECT_EQ(mask.at<uint8_t>(1, 1), 255);
      EXPECT_EQ(cv::countNonZero(mask), 1);
    }
  // A value with only the low byte set must count in both byte orders.
  sensor_msgs::Image one = toImageMsg(cv::Mat::zeros(1, 2, CV_8UC1), enc::MONO16);
  one.data[2] = 1;  // pixel 1 = 1 (little endian) or 256 (big endian)
  for (uint8_t big_endian : {0, 1})
  {
    one.is_bigendian = big_endian;
    cv::Mat mask;
    ASSERT_EQ(imageToMask(one, &mask), "");
    EXPECT_EQ(mask.at<uint8_t>(0, 0), 0);
    EXPECT_EQ(mask.at<uint8_t>(0, 1), 255);
  }
}

TEST(ImageInput, RowPaddingIsSkipped)
{
  const cv::Mat figure = drawFigure(37, 29);
  for (const std::string& encoding : supportedEncodings())
  {
    SCOPED_TRACE(encoding);
    cv::Mat mask;
    ASSERT_EQ(imageToMask(toImageMsg(figure, encoding, 6), &mask), "");  // padding filled with 0xAB
    EXPECT_TRUE(mask.isContinuous());
    EXPECT_EQ(differingPixels(binary(mask), binary(figure)), 0);
  }
}

TEST(ImageInput, MaskOwnsItsDataAfterTheMessageIsGone)
{
  cv::Mat mask;
  {
    sensor_msgs::Image msg = toImageMsg(drawFigure(), enc::MONO8);
    ASSERT_EQ(imageToMask(msg, &mask), "");
    std::fill(msg.data.begin(), msg.data.end(), 0);
  }
  EXPECT_EQ(differingPixels(binary(mask), binary(drawFigure())), 0);
}

TEST(ImageInput, UnsupportedEncodingsAreRefusedByName)
{
  for (const std::string& encoding : {enc::TYPE_32FC1, enc::TYPE_64FC1, enc::BAYER_RGGB8, enc::YUV422,
                                     enc::TYPE_8UC3, std::string("made-up"), std::string("")})
  {
    SCOPED_TRACE(encoding);
    EXPECT_FALSE(isSupportedEncoding(encoding));
    sensor_msgs::Image msg = toImageMsg(drawFigure(), enc::MONO8);
    msg.encoding = encoding;
    cv::Mat mask(2, 2, CV_8UC1);
    const std::string error = imageToMask(msg, &mask);
    EXPECT_NE(error.find("unsupported encoding '" + encoding + "'"), std::string::npos) << error;
    EXPECT_TRUE(mask.empty());
  }
}

struct MalformedCase
{
  const char* name;
  std::function<void(sensor_msgs::Image&)> damage;
  const char* reason;
};

TEST(ImageInput, MalformedImagesGiveAReasonNotAnException)
{
  const std::vector<MalformedCase> cases = {
      {"zero width", [](sensor_msgs::Image& m) { m.width = 0; }, "empty image"},
      {"zero height", [](sensor_msgs::Image& m) { m.height = 0; }, "empty image"},
      {"step below width", [](sensor_msgs::Image& m) { m.step = m.width - 1; }, "step"},
      {"step zero", [](sensor_msgs::Image& m) { m.step = 0; }, "step"},
      {"data too short", [](sensor_msgs::Image& m) { m.data.resize(m.data.size() - 1); }, "data size"},
      {"data too long", [](sensor_msgs::Image& m) { m.data.push_back(0); }, "data size"},
      {"no data", [](sensor_msgs::Image& m) { m.data.clear(); }, "data size"},
      {"height larger than data", [](sensor_msgs::Image& m) { m.height *= 2; }, "data size"},
      {"over the side limit", [](sensor_msgs::Image& m) { m.width = 8193; m.step = 8193; }, "size limit"},
      {"huge dimensions, tiny data",
       [](sensor_msgs::Image& m) { m.width = 4000000000u; m.height = 4000000000u; m.step = 4000000000u; },
       "size limit"},
  };
  for (const MalformedCase& c : cases)
  {
    SCOPED_TRACE(c.name);
    sensor_msgs::Image msg = toImageMsg(drawFigure(), enc::MONO8);
    c.damage(msg);
    cv::Mat mask;
    std::string error;
    EXPECT_NO_THROW(error = imageToMask(msg, &mask));
    EXPECT_NE(error.find(c.reason), std::string::npos) << error;
    EXPECT_TRUE(mask.empty());
  }
}

TEST(ImageInput, SixteenBitStepMustBeWholePixels)
{
  sensor_msgs::Image msg = toImageMsg(drawFigure(), enc::MONO16);
  msg.step += 1;
  msg.data.resize(static_cast<size_t>(msg.step) * msg.height);
  cv::Mat mask;
  const std::string error = imageToMask(msg, &mask);
  EXPECT_NE(error.find("not a multiple"), std::string::npos) << error;
}

TEST(ImageInput, PixelCountLimitIsApplied)
{
  ImageLimits limits;
  limits.max_pixels = 160 * 120 - 1;
  cv::Mat mask;
  EXPECT_NE(imageToMask(toImageMsg(drawFigure(), enc::MONO8), &mask, limits).find("size limit"), std::string::npos);
  limits.max_pixels = 160 * 120;
  EXPECT_EQ(imageToMask(toImageMsg(drawFigure(), enc::MONO8), &mask, limits), "");
}

TEST(ImageInput, ProductsOfLargeFieldsDoNotOverflow)
{
  // width * height * bpp and step * height exceed 32 bits; a 32-bit product would wrap to a small number.
  ImageLimits no_limits;
  no_limits.max_side = std::numeric_limits<int>::max();
  no_limits.max_pixels = std::numeric_limits<long>::max();
  sensor_msgs::Image msg;
  msg.encoding = enc::BGRA8;
  msg.width = 1u << 30;
  msg.height = 4;
  msg.step = 0;  // 4 * width wraps to 0 in 32 bits
  cv::Mat mask;
  EXPECT_NE(imageToMask(msg, &mask, no_limits).find("step"), std::string::npos);
  msg.step = 1u << 31;
  msg.width = 1u << 29;  // 4 bytes * 2^29 = 2^31 = step
  msg.height = 2;        // step * height = 2^32 wraps to 0 = data.size()
  EXPECT_NE(imageToMask(msg, &mask, no_limits).find("data size"), std::string::npos);
}

TEST(ImageInput, NullOutputIsAnErrorNotACrash)
{
  EXPECT_FALSE(imageToMask(toImageMsg(drawFigure(), enc::MONO8), nullptr).empty());
}

// ---- the one image check of every nodelet (checkImage) ---------------------------------------------

TEST(ImageCheck, OnlyTheListedEncodingsPassAndTheRefusalNamesThem)
{
  const sensor_msgs::Image msg = toImageMsg(cv::Mat::zeros(4, 5, CV_8UC3), enc::BGR8);
  EXPECT_EQ(checkImage(msg, {enc::BGR8, enc::MONO8}), "");
  EXPECT_EQ(checkImage(msg, {enc::RGB8, enc::MONO8}), "unsupported encoding 'bgr8' (expected rgb8 or mono8)");
}

TEST(ImageCheck, DataLongerOrShorterThanStepTimesHeightIsRefused)
{
  sensor_msgs::Image msg = toImageMsg(cv::Mat::zeros(4, 5, CV_8UC3), enc::BGR8);
  msg.data.push_back(0);
  EXPECT_NE(checkImage(msg, {enc::BGR8}).find("data size"), std::string::npos);
  msg.data.resize(msg.data.size() - 2);
  EXPECT_NE(checkImage(msg, {enc::BGR8}).find("data size"), std::string::npos);
}

TEST(ImageCheck, DepthEncodingsNeedWholeChannelsPerStep)
{
  sensor_msgs::Image msg;  // a 32FC1 depth image, 3x2
  msg.encoding = enc::TYPE_32FC1;
  msg.width = 3;
  msg.height = 2;
  msg.step = 12;
  msg.data.resize(24);
  EXPECT_EQ(checkImage(msg, {enc::TYPE_32FC1, enc::TYPE_16UC1}), "");
  msg.step = 10;  // less than 3 * 4 bytes
  msg.data.resize(20);
  EXPECT_NE(checkImage(msg, {enc::TYPE_32FC1}).find("smaller than width"), std::string::npos);
  msg.step = 14;  // not a multiple of 4
  msg.data.resize(28);
  EXPECT_NE(checkImage(msg, {enc::TYPE_32FC1}).find("not a multiple"), std::string::npos);
}

// ---- conversions ---------------------------------------------------------------------------------

namespace
{
// The ROI's offset and size are (x, y, w, h) pixels.
void expectRoi(const sensor_msgs::RegionOfInterest& roi, uint32_t x, uint32_t y, uint32_t w, uint32_t h)
{
  EXPECT_EQ(roi.x_offset, x);
  EXPECT_EQ(roi.y_offset, y);
  EXPECT_EQ(roi.width, w);
  EXPECT_EQ(roi.height, h);
}
}  // namespace

TEST(Conversions, RoiHoldsThePixelsWhoseCentresLieInTheBox)
{
  // The core puts pixel i's centre at i: [10.4, 15.6] holds the centres of columns 11..15, [20.6, 27.6] rows 21..27.
  const sensor_msgs::RegionOfInterest roi = toRoi(cv::Rect2f(10.4f, 20.6f, 5.2f, 7.0f), 100, 100);
  expectRoi(roi, 11u, 21u, 5u, 7u);
  EXPECT_FALSE(roi.do_rectify);
}

// Issue 15 (the camera box sat left of the labels): a torso box whose sides are a silhouette's contour through the
// centres of columns 10..29 and rows 20..29 is those pixels. floor / ceil published columns 10..28: the box lost its
// right column and sat half a pixel left of the figure, on every path (vtest 0-299: the best boxes' centre 0.80 px left
// of the labels' before, 0.30 px after).
TEST(Conversions, RoiOfABoxOnAContourHoldsTheColumnsAndRowsTheContourRunsThrough)
{
  const sensor_msgs::RegionOfInterest roi = toRoi(cv::Rect2f(10.f, 20.f, 19.f, 9.f), 100, 100);
  expectRoi(roi, 10u, 20u, 20u, 10u);
  // Over boxes at every sub-pixel offset and size, the ROI is centred on the box (+ half a pixel: the ROI's [x, x +
  // width) puts pixel i at [i, i + 1)) and as large as it on average: its edges are the nearest, no bias either way
  // (floor / ceil: 0.5 px left, 1 px wider).
  double centre = 0.0, size = 0.0;
  int n = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j, ++n)
    {
      const cv::Rect2f box(30.f + 0.025f * static_cast<float>(i), 30.f, 12.f + 0.025f * static_cast<float>(j), 5.f);
      const sensor_msgs::RegionOfInterest r = toRoi(box, 100, 100);
      centre += (r.x_offset + 0.5 * r.width) - (box.x + 0.5 * box.width + 0.5);
      size += static_cast<double>(r.width) - box.width;
    }
  EXPECT_NEAR(centre / n, 0.0, 0.02);
  EXPECT_NEAR(size / n, 0.0, 0.02);
}

TEST(Conversions, ABoxBetweenTwoPixelCentresGetsThePixelItsCentreLiesIn)
{
  const sensor_msgs::RegionOfInterest roi = toRoi(cv::Rect2f(10.1f, 20.6f, 0.3f, 0.3f), 100, 100);
  expectRoi(roi, 10u, 21u, 1u, 1u);
}

TEST(Conversions, RoiIsClippedToTheImage)
{
  const sensor_msgs::RegionOfInterest roi = toRoi(cv::Rect2f(-5.f, 90.f, 20.f, 20.f), 100, 95);
  expectRoi(roi, 0u, 90u, 16u, 5u);  // width: the centres of columns 0..15
}

TEST(Conversions, DegenerateBoxesGiveAnEmptyRoi)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const cv::Rect2f& box : {cv::Rect2f(), cv::Rect2f(5, 5, 0, 10), cv::Rect2f(5, 5, 10, -1),
                                cv::Rect2f(200, 200, 10, 10), cv::Rect2f(-50, -50, 10, 10), cv::Rect2f(nan, 0, 10, 10),
                                cv::Rect2f(0, 0, nan, 10)})
  {
    const sensor_msgs::RegionOfInterest roi = toRoi(box, 100, 100);
    EXPECT_EQ(roi.x_offset + roi.y_offset + roi.width + roi.height, 0u) << box;
  }
}

TEST(Conversions, PolygonKeepsPointsInOrderWithZeroZ)
{
  const std::vector<cv::Point2f> outline = {{1.5f, 2.f}, {10.f, 2.25f}, {5.f, 9.f}};
  const geometry_msgs::Polygon polygon = toPolygon(outline);
  ASSERT_EQ(polygon.points.size(), 3u);
  for (size_t i = 0; i < outline.size(); ++i)
  {
    EXPECT_FLOAT_EQ(polygon.points[i].x, outline[i].x);
    EXPECT_FLOAT_EQ(polygon.points[i].y, outline[i].y);
    EXPECT_FLOAT_EQ(polygon.points[i].z, 0.f);
  }
  EXPECT_EQ(fromPolygon(polygon), outline);
}

TEST(Conversions, SegmentRoundTripsOutlineAreaAndLabel)
{
  Segment segment;
  segment.outline = {{0, 0}, {4, 0}, {4, 3}};
  segment.area = 6.0;
  segment.label = "torso";
  const SegmentMsg msg = toMsg(segment);
  EXPECT_FLOAT_EQ(msg.area, 6.f);
  EXPECT_EQ(msg.label, "torso");
  const Segment back = fromMsg(msg);
  EXPECT_EQ(back.outline, segment.outline);
  EXPECT_DOUBLE_EQ(back.area, 6.0);
  EXPECT_EQ(back.label, "torso");
}

namespace
{
FrameResult twoSegmentResult()
{
  FrameResult result;
  result.ok = true;
  Segment big, small;
  big.area = 300;
  big.outline = {{10, 10}, {30, 10}, {30, 25}, {10, 25}};
  big.label = "torso";
  small.area = 40;
  small.outline = {{40, 40}, {48, 40}, {44, 50}};
  result.segmentation.segments = {big, small};
  result.torso.valid = true;
  result.torso.box = cv::Rect2f(10, 10, 20, 15);
  result.torso.confidence = 0.8f;
  result.torso.segment_index = 0;
  return result;
}

std_msgs::Header someHeader()
{
  std_msgs::Header header;
  header.seq = 42;
  header.stamp = ros::Time(1234, 5678);
  header.frame_id = "silhouette_camera";
  return header;
}
}  // namespace

TEST(Conversions, TorsoStampedCopiesHeaderSegmentsBoxAndConfidence)
{
  const TorsoStamped msg = toMsg(twoSegmentResult(), someHeader(), 100, 80);
  EXPECT_EQ(msg.header.seq, 42u);
  EXPECT_EQ(msg.header.stamp, ros::Time(1234, 5678));
  EXPECT_EQ(msg.header.frame_id, "silhouette_camera");
  ASSERT_EQ(msg.segments.size(), 2u);
  EXPECT_FLOAT_EQ(msg.segments[0].area, 300.f);
  EXPECT_EQ(msg.segments[0].label, "torso");
  EXPECT_EQ(msg.segments[0].polygon.points.size(), 4u);
  EXPECT_FLOAT_EQ(msg.segments[1].area, 40.f);
  EXPECT_EQ(msg.segments[1].label, "");
  EXPECT_EQ(msg.torso_segment, 0);
  EXPECT_EQ(msg.box.x_offset, 10u);
  EXPECT_EQ(msg.box.y_offset, 10u);
  EXPECT_EQ(msg.box.width, 21u);   // the box [10, 30] x [10, 25] holds the centres of columns 10..30, rows 10..25
  EXPECT_EQ(msg.box.height, 16u);
  EXPECT_FLOAT_EQ(msg.confidence, 0.8f);
}

TEST(Conversions, InvalidTorsoGivesEmptyBoxZeroConfidenceAndNoTorsoSegment)
{
  FrameResult result = twoSegmentResult();
  result.torso.valid = false;  // the rest is left over on purpose: it must not leak into the message
  const TorsoStamped msg = toMsg(result, someHeader(), 100, 80);
  EXPECT_EQ(msg.box.width, 0u);
  EXPECT_EQ(msg.box.height, 0u);
  EXPECT_EQ(msg.confidence, 0.f);
  EXPECT_EQ(msg.torso_segment, -1);
  EXPECT_EQ(msg.segments.size(), 2u);  // the figure's segments are still reported
  EXPECT_EQ(msg.header.frame_id, "silhouette_camera");
}

TEST(Conversions, RefusedFrameGivesAnEmptyMessageWithTheHeader)
{
  FrameResult result = twoSegmentResult();
  result.ok = false;
  const TorsoStamped msg = toMsg(result, someHeader(), 100, 80);
  EXPECT_TRUE(msg.segments.empty());
  EXPECT_EQ(msg.torso_segment, -1);
  EXPECT_EQ(msg.box.width, 0u);
  EXPECT_EQ(msg.header.seq, 42u);
}

TEST(Conversions, OutOfRangeTorsoIndexAndConfidenceAreSanitised)
{
  FrameResult result = twoSegmentResult();
  result.torso.segment_index = 2;  // only two segments
  result.torso.confidence = 1.7f;
  TorsoStamped msg = toMsg(result, someHeader(), 100, 80);
  EXPECT_EQ(msg.torso_segment, -1);
  EXPECT_FLOAT_EQ(msg.confidence, 1.f);
  result.torso.confidence = std::numeric_limits<float>::quiet_NaN();
  msg = toMsg(result, someHeader(), 100, 80);
  EXPECT_EQ(msg.confidence, 0.f);
  result.torso.segment_index = -1;  // combined torso: a box but no single segment
  result.torso.confidence = 0.5f;
  msg = toMsg(result, someHeader(), 100, 80);
  EXPECT_EQ(msg.torso_segment, -1);
  EXPECT_GT(msg.box.width, 0u);
}

// ---- parameters ----------------------------------------------------------------------------------

namespace
{
FigureResult figureResult(int id, TrackState state, bool confirmed, float x)
{
  FigureResult f;
  f.track_id = id;
  f.state = state;
  f.confirmed = confirmed;
  f.published = confirmed;
  f.age = 7;
  f.missed = state == TrackState::Tracked ? 0 : 2;
  f.figure_box = cv::Rect2f(x, 5, 30, 60);
  f.torso.valid = true;
  f.torso.box = cv::Rect2f(x + 5, 15, 20, 20);
  f.torso.confidence = 0.5f;
  return f;
}
}  // namespace

TEST(Conversions, TorsoArrayHoldsConfirmedTracksInIdOrderAndIndexesThePrimary)
{
  FrameResult result;
  result.ok = true;
  result.figures = {figureResult(1, TrackState::Occluded, true, 10), figureResult(4, TrackState::Tracked, false, 50),
                    figureResult(6, TrackState::Tracked, true, 60), figureResult(9, TrackState::Tracked, false, 80)};
  result.figures[2].segmentation = twoSegmentResult().segmentation;
  result.figures[2].torso.segment_index = 1;
  result.primary = 2;
  const TorsoArray msg = toArrayMsg(result, someHeader(), 100, 80);
  EXPECT_EQ(msg.header.seq, 42u);
  EXPECT_EQ(msg.header.frame_id, "silhouette_camera");
  ASSERT_EQ(msg.torsos.size(), 2u);  // the unconfirmed, non-primary tracks 4 and 9 are left out
  EXPECT_EQ(msg.torsos[0].track_id, 1);
  EXPECT_EQ(msg.torsos[0].state, "occluded");
  EXPECT_EQ(msg.torsos[0].missed, 2u);
  EXPECT_TRUE(msg.torsos[0].segments.empty());
  EXPECT_EQ(msg.torsos[1].track_id, 6);
  EXPECT_EQ(msg.torsos[1].state, "tracked");
  EXPECT_EQ(msg.torsos[1].age, 7u);
  EXPECT_EQ(msg.primary, 1);
  ASSERT_EQ(msg.torsos[1].segments.size(), 2u);
  EXPECT_EQ(msg.torsos[1].torso_segment, 1);
  EXPECT_EQ(msg.torsos[1].box.x_offset, 65u);
  EXPECT_EQ(msg.torsos[1].box.width, 21u);  // the torso box's pixel centres (pixelBox)
  EXPECT_EQ(msg.torsos[1].figure_box.x_offset, 60u);  // the figure box counts pixels already
  EXPECT_EQ(msg.torsos[1].figure_box.height, 60u);
  EXPECT_FLOAT_EQ(msg.torsos[1].confidence, 0.5f);

  result.primary = 3;  // an unconfirmed primary (the only figure seen at start-up) is published
  const TorsoArray start = toArrayMsg(result, someHeader(), 100, 80);
  ASSERT_EQ(start.torsos.size(), 3u);
  EXPECT_EQ(start.torsos[start.primary].track_id, 9);
}

TEST(Conversions, TorsoArrayHoldsAnUnconfirmedTrackTheTrackerMarksPublished)
{
  FrameResult result;
  result.ok = true;
  result.figures = {figureResult(1, TrackState::Tracked, true, 10), figureResult(4, TrackState::Tracked, false, 50),
                    figureResult(9, TrackState::Tracked, false, 80)};
  result.figures[1].published = true;  // publish_unconfirmed: a person's first frames
  result.figures[1].torso.confidence = 0.2f;
  result.primary = 0;
  const TorsoArray msg = toArrayMsg(result, someHeader(), 100, 80);
  ASSERT_EQ(msg.torsos.size(), 2u);  // 9 is neither published nor primary
  EXPECT_EQ(msg.torsos[1].track_id, 4);
  EXPECT_FLOAT_EQ(msg.torsos[1].confidence, 0.2f);
}

TEST(Conversions, RefusedFrameGivesAnEmptyTorsoArrayWithTheHeader)
{
  FrameResult refused;
  refused.figures = {figureResult(1, TrackState::Tracked, true, 10)};
  refused.primary = 0;
  const TorsoArray msg = toArrayMsg(refused, someHeader(), 100, 80);
  EXPECT_EQ(msg.header.seq, 42u);
  EXPECT_TRUE(msg.torsos.empty());
  EXPECT_EQ(msg.primary, -1);
}

TEST(Parameters, CfgDefaultsAreTheCoreDefaults)
{
  const PipelineParams from_cfg = toPipelineParams(defaultConfig());
  // Start from the minima so that a field toConfig() forgets keeps a non-default value and fails below.
  TorsoTrackerConfig round_trip = TorsoTrackerConfig::__getMin__();
  toConfig(PipelineParams(), &round_trip);
  const auto& descriptions = TorsoTrackerConfig::__getParamDescriptions__();
  for (const auto& d : descriptions)
  {
    boost::any a, b;
    d->getValue(defaultConfig(), a);
    d->getValue(round_trip, b);
    if (d->type == "double")
    {
      EXPECT_DOUBLE_EQ(boost::any_cast<double>(a), boost::any_cast<double>(b)) << d->name;
    }
    else if (d->type == "int")
    {
      EXPECT_EQ(boost::any_cast<int>(a), boost::any_cast<int>(b)) << d->name;
    }
    else
    {
      ASSERT_EQ(d->type, "bool") << d->name;
      EXPECT_EQ(boost::any_cast<bool>(a), boost::any_cast<bool>(b)) << d->name;
    }
  }
  EXPECT_EQ(validateParams(from_cfg), "");
}

TEST(Parameters, EveryCfgFieldReachesTheCoreAndBack)
{
  TorsoTrackerConfig config = defaultConfig();
  config.sigma = 2.5;
  config.window_size = 9;
  config.morph_size = 7;
  config.threshold = 100;
  config.tolerance = 2.0;
  config.preprocess_mode = 1;
  config.dog_delta = 0.7;
  config.min_figure_area = 99.0;
  config.sample_spacing = 4.0;
  config.contour_smoothing = 0.5;
  config.num_segments = 8;
  config.merge_rule = 1;
  config.merge_ratio = 1.2;
  config.persistence_ratio = 2.0;
  config.min_area_fraction = 0.05;
  config.neck_ratio = 0.55;
  config.limb_width = 0.9;
  config.limb_elongation = 2.5;
  config.min_part_fraction = 0.03;
  config.hip_height = 0.5;
  config.use_matching = false;
  config.hausdorff_fraction = 0.6;
  config.search_radius = 20;
  config.accept_distance = 2.0;
  config.max_match_distance = 6.0;
  config.drift_correction = false;
  config.regression = false;
  config.max_missed_frames = 3;
  config.max_figures = 2;
  config.min_figure_fraction = 0.4;
  config.max_bridge = 0.35;
  config.gate_distance = 0.8;
  config.gate_area_ratio = 4.0;
  config.merge_area_ratio = 1.7;
  config.hold_frames = 12;
  config.confirm_frames = 5;
  const PipelineParams p = toPipelineParams(config);
  EXPECT_EQ(p.preprocess.mode, PreprocessMode::ThesisDoG);
  EXPECT_DOUBLE_EQ(p.preprocess.sigma, 2.5);
  EXPECT_EQ(p.preprocess.morph_size, 7);
  EXPECT_EQ(p.preprocess.threshold, 100);
  EXPECT_DOUBLE_EQ(p.preprocess.dog_delta, 0.7);
  EXPECT_DOUBLE_EQ(p.preprocess.min_figure_area, 99.0);
  EXPECT_DOUBLE_EQ(p.sampling.spacing, 4.0);
  EXPECT_DOUBLE_EQ(p.sampling.smoothing_sigma, 0.5);
  EXPECT_EQ(p.segmentation.num_segments, 8);
  EXPECT_EQ(p.segmentation.merge_rule, MergeRule::Persistence);
  EXPECT_DOUBLE_EQ(p.segmentation.merge_ratio, 1.2);
  EXPECT_DOUBLE_EQ(p.segmentation.persistence_ratio, 2.0);
  EXPECT_DOUBLE_EQ(p.segmentation.min_area_fraction, 0.05);
  EXPECT_DOUBLE_EQ(p.segmentation.narrowing.neck_ratio, 0.55);
  EXPECT_DOUBLE_EQ(p.segmentation.narrowing.limb_width, 0.9);
  EXPECT_DOUBLE_EQ(p.segmentation.narrowing.elongation, 2.5);
  EXPECT_DOUBLE_EQ(p.segmentation.narrowing.min_part_fraction, 0.03);
  EXPECT_DOUBLE_EQ(p.segmentation.narrowing.hip_height, 0.5);
  EXPECT_EQ(p.tracker.window_size, 9);
  EXPECT_DOUBLE_EQ(p.tracker.tolerance, 2.0);
  EXPECT_FALSE(p.tracker.use_matching);
  EXPECT_DOUBLE_EQ(p.tracker.hausdorff_fraction, 0.6);
  EXPECT_EQ(p.tracker.search_radius, 20);
  EXPECT_DOUBLE_EQ(p.tracker.accept_distance, 2.0);
  EXPECT_DOUBLE_EQ(p.tracker.max_match_distance, 6.0);
  EXPECT_FALSE(p.tracker.drift_correction);
  EXPECT_FALSE(p.tracker.regression);
  EXPECT_EQ(p.tracker.max_missed_frames, 3);
  EXPECT_EQ(p.figures.max_figures, 2);
  EXPECT_DOUBLE_EQ(p.figures.min_figure_fraction, 0.4);
  EXPECT_DOUBLE_EQ(p.figures.max_bridge, 0.35);
  EXPECT_DOUBLE_EQ(p.figures.gate_distance, 0.8);
  EXPECT_DOUBLE_EQ(p.figures.gate_area_ratio, 4.0);
  EXPECT_DOUBLE_EQ(p.figures.merge_area_ratio, 1.7);
  EXPECT_EQ(p.figures.hold_frames, 12);
  EXPECT_EQ(p.figures.confirm_frames, 5);

  TorsoTrackerConfig back = defaultConfig();
  toConfig(p, &back);
  dynamic_reconfigure::Config a, b;
  config.__toMessage__(a);
  back.__toMessage__(b);
  EXPECT_EQ(a, b);
}

TEST(Parameters, DefaultYamlFileEqualsTheCfgDefaults)
{
  TorsoTrackerConfig config = defaultConfig();
  config.sigma = 9.0;  // must be overwritten by the file
  ASSERT_EQ(loadConfigFile(std::string(TORSO_TRACKER_SOURCE_DIR) + "/config/default.yaml", &config), "");
  dynamic_reconfigure::Config a, b;
  config.__toMessage__(a);
  defaultConfig().__toMessage__(b);
  EXPECT_EQ(a, b);
}

// Issue 15 (the camera box was 3.4 px too wide on vtest 0-299): the tracker's preprocessing blurs the silhouette
// (sigma 1.5, a 7 px kernel) and thresholds it; at the silhouette default 80 the first pixel outside a straight edge
// (93 of 255 there: the kernel's weights at 1..3 px) becomes figure, so every figure grows a pixel on every side. The
// camera path (config/camera.yaml over config/default.yaml) keeps an edge where the front end put it.
TEST(Parameters, TheCameraPathsPreprocessingKeepsAStraightSilhouetteEdgeWhereItIs)
{
  TorsoTrackerConfig config = defaultConfig();
  ASSERT_EQ(loadConfigFile(std::string(TORSO_TRACKER_SOURCE_DIR) + "/config/default.yaml", &config), "");
  const PipelineParams silhouette_path = toPipelineParams(config);
  ASSERT_EQ(loadConfigFile(std::string(TORSO_TRACKER_SOURCE_DIR) + "/config/camera.yaml", &config), "");
  const PipelineParams camera_path = toPipelineParams(config);
  cv::Mat image = cv::Mat::zeros(200, 120, CV_8UC1);
  const cv::Rect figure(40, 30, 20, 120);  // columns 40..59, rows 30..149
  image(figure).setTo(255);
  EXPECT_EQ(preprocess(image, camera_path.preprocess).figure_box, figure);
  // What the silhouette path still does (its box proportions were fitted with it).
  EXPECT_EQ(preprocess(image, silhouette_path.preprocess).figure_box, cv::Rect(39, 29, 22, 122));
}

TEST(Parameters, YamlFileOverridesOnlyItsKeys)
{
  const std::string path = writeTemp("partial.yaml", "sigma: 2\nuse_matching: false\nnum_segments: 4\nlazy: false\n");
  TorsoTrackerConfig config = defaultConfig();
  ASSERT_EQ(loadConfigFile(path, &config), "");
  EXPECT_DOUBLE_EQ(config.sigma, 2.0);  // an integer is fine for a double
  EXPECT_FALSE(config.use_matching);
  EXPECT_EQ(config.num_segments, 4);
  EXPECT_EQ(config.threshold, defaultConfig().threshold);
  std::remove(path.c_str());
}

TEST(Parameters, BadYamlFilesAreExplained)
{
  struct BadFile
  {
    const char* text;
    const char* reason;
  };
  const std::vector<BadFile> files = {
      {"sigmaa: 1.5\n", "unknown parameter 'sigmaa'"},
      {"threshold: 300\n", "outside"},
      {"sigma: -1.0\n", "outside"},
      {"window_size: 7.5\n", "must be an integer"},
      {"sigma: abc\n", "must be a number"},
      {"use_matching: 3\n", "true or false"},
      {"[1, 2, 3]\n", "map"},
      {"sigma: [1\n", "parse"},
  };
  for (const BadFile& f : files)
  {
    SCOPED_TRACE(f.text);
    const std::string path = writeTemp("bad.yaml", f.text);
    TorsoTrackerConfig config = defaultConfig();
    std::string error;
    EXPECT_NO_THROW(error = loadConfigFile(path, &config));
    EXPECT_NE(error.find(f.reason), std::string::npos) << error;
    std::remove(path.c_str());
  }
  TorsoTrackerConfig config;
  EXPECT_NE(loadConfigFile("/nonexistent/params.yaml", &config).find("cannot open"), std::string::npos);
}

// ---- one table: every row, both directions, its level ----------------------------------------------

namespace
{
// Another valid value of the row `d`: a step towards its max (or min), the other bool, the other enum value.
boost::any nudged(const TorsoTrackerConfig::AbstractParamDescriptionConstPtr& d)
{
  boost::any def, lo, hi;
  d->getValue(defaultConfig(), def);
  d->getValue(TorsoTrackerConfig::__getMin__(), lo);
  d->getValue(TorsoTrackerConfig::__getMax__(), hi);
  if (d->type == "bool")
    return !boost::any_cast<bool>(def);
  if (d->type == "int")
  {
    const int v = boost::any_cast<int>(def);
    return v < boost::any_cast<int>(hi) ? v + 1 : v - 1;
  }
  const double v = boost::any_cast<double>(def), top = boost::any_cast<double>(hi);
  return v < top ? v + 0.1 * (top - v) : v - 0.1 * (v - boost::any_cast<double>(lo));
}

TorsoTrackerConfig withValue(TorsoTrackerConfig config, const TorsoTrackerConfig::AbstractParamDescriptionConstPtr& d,
                             const boost::any& value)
{
  dynamic_reconfigure::Config msg;
  if (d->type == "bool")
    msg.bools.push_back([&] { dynamic_reconfigure::BoolParameter p; p.name = d->name; p.value = boost::any_cast<bool>(value); return p; }());
  else if (d->type == "int")
    msg.ints.push_back([&] { dynamic_reconfigure::IntParameter p; p.name = d->name; p.value = boost::any_cast<int>(value); return p; }());
  else
    msg.doubles.push_back([&] { dynamic_reconfigure::DoubleParameter p; p.name = d->name; p.value = boost::any_cast<double>(value); return p; }());
  d->fromMessage(msg, config);
  return config;
}

bool sameConfig(const TorsoTrackerConfig& a, const TorsoTrackerConfig& b)
{
  dynamic_reconfigure::Config ma, mb;
  a.__toMessage__(ma);
  b.__toMessage__(mb);
  return ma == mb;
}

int trackIdAfter(Pipeline* pipeline, double stamp)
{
  const FrameResult r = pipeline->process(drawFigure(), stamp);
  return r.ok && r.primary >= 0 ? r.figures[static_cast<size_t>(r.primary)].track_id : -1;
}
}  // namespace

TEST(Parameters, EveryRowReachesTheCoreAndComesBackUnchanged)
{
  for (const auto& d : TorsoTrackerConfig::__getParamDescriptions__())
  {
    SCOPED_TRACE(d->name);
    const TorsoTrackerConfig changed = withValue(defaultConfig(), d, nudged(d));
    ASSERT_FALSE(sameConfig(changed, defaultConfig()));
    const PipelineParams core = toPipelineParams(changed);
    EXPECT_EQ(validateParams(core), "");
    TorsoTrackerConfig back = defaultConfig();
    toConfig(core, &back);
    EXPECT_TRUE(sameConfig(back, changed));
    EXPECT_FALSE(sameConfig(back, defaultConfig())) << "the core field of the row does not follow it";
  }
}

TEST(Parameters, ChangingAResetLevelParameterResetsTheTrackerALevelZeroOneDoesNot)
{
  int resets = 0, keeps = 0;
  for (const auto& d : TorsoTrackerConfig::__getParamDescriptions__())
  {
    SCOPED_TRACE(d->name + " (level " + std::to_string(d->level) + ")");
    Pipeline pipeline(toPipelineParams(defaultConfig()));
    int before = -1;
    for (int i = 0; i < 5; ++i)
      before = trackIdAfter(&pipeline, 0.1 * i);
    ASSERT_GT(before, 0);
    // The nodelet's path: the reconfigured config, converted, handed to the pipeline.
    ASSERT_EQ(pipeline.setParams(toPipelineParams(withValue(defaultConfig(), d, nudged(d)))), "");
    const int after = trackIdAfter(&pipeline, 0.5);
    if ((d->level & 1u) != 0)
    {
      EXPECT_NE(after, before) << "a RESET parameter kept the old track";
      ++resets;
    }
    else
    {
      EXPECT_EQ(after, before) << "a level-0 parameter reset the tracker";
      ++keeps;
    }
  }
  EXPECT_GE(resets, 20);  // sigma ... box_model, regression, tracker_method among them
  EXPECT_GE(keeps, 20);
}

// ---- issue 19: what a parameter file may not do -----------------------------------------------------

namespace
{
std::string loadError(const std::string& text, TorsoTrackerConfig* config = nullptr)
{
  const std::string path = writeTemp("params.yaml", text);
  TorsoTrackerConfig local = defaultConfig();
  const std::string error = loadConfigFile(path, config ? config : &local);
  std::remove(path.c_str());
  return error;
}

void expectRejected(const std::string& text, const std::vector<std::string>& words)
{
  SCOPED_TRACE(text);
  TorsoTrackerConfig config = defaultConfig();
  const std::string error = loadError(text, &config);
  for (const std::string& w : words)
    EXPECT_NE(error.find(w), std::string::npos) << "'" << w << "' not in: " << error;
  EXPECT_TRUE(sameConfig(config, defaultConfig())) << "a rejected file changed the parameters";
}
}  // namespace

TEST(ParameterFile, WrongTypeNamesTheKeyAndTheValue)
{
  expectRejected("sigma: abc\n", {"sigma = 'abc'", "must be a number"});
  expectRejected("sigma: \"1.5\"\n", {"sigma = '1.5'", "must be a number"});  // quoted: a string, as for rosparam
  expectRejected("sigma: [1, 2]\n", {"sigma = a list"});
}

TEST(ParameterFile, OutOfRangeNamesTheRange)
{
  expectRejected("threshold: 300\n", {"threshold = 300 is outside [1, 254]"});
}

TEST(ParameterFile, NonIntegerForAnIntegerParameterIsRejected)
{
  expectRejected("num_segments: 2.5\n", {"num_segments = 2.5 must be an integer"});
}

TEST(ParameterFile, NegativeCountIsRejected)
{
  expectRejected("max_figures: -4\n", {"max_figures = -4 is outside [1, 16]"});
}

TEST(ParameterFile, UnknownKeyIsRejected)
{
  expectRejected("sigma: 2.0\nno_such_parameter: 1\n", {"unknown parameter 'no_such_parameter'"});
}

TEST(ParameterFile, NanAndInfinityAreRejectedForEveryDoubleParameter)
{
  int checked = 0;
  for (const auto& d : TorsoTrackerConfig::__getParamDescriptions__())
  {
    if (d->type != "double")
      continue;
    for (const std::string v : {".nan", ".NaN", ".inf", "-.inf", "+.inf"})
    {
      expectRejected(d->name + ": " + v + "\n", {d->name + " = " + v, "must be a finite number"});
      ++checked;
    }
  }
  EXPECT_GE(checked, 5 * 30);
  expectRejected("sigma: 1e999\n", {"sigma = 1e999 must be a finite number"});  // beyond double
  for (const char* name : {"torso_top", "torso_bottom", "torso_half_width", "head_band", "run_weight", "run_quantile"})
    expectRejected(std::string(name) + ": .nan\n", {name});
}

TEST(ParameterFile, TorsoTopMustBeAboveTorsoBottom)
{
  expectRejected("torso_top: 0.6\ntorso_bottom: 0.3\n", {"torso_top = 0.6 must be below torso_bottom = 0.3"});
  expectRejected("torso_top: 0.5\n", {"torso_top = 0.5 must be below torso_bottom = 0.48"});
  EXPECT_EQ(loadError("torso_top: 0.3\ntorso_bottom: 0.6\n"), "");
}

TEST(ParameterFile, IntegersDoNotWrapAndPrintAsWritten)
{
  expectRejected("threshold: 4294967496\n", {"threshold = 4294967496 is outside"});
  expectRejected("window_size: 4294967297\n", {"window_size = 4294967297 is outside"});
  expectRejected("window_size: 2147483648\n", {"window_size = 2147483648 is outside"});
  expectRejected("window_size: -2147483649\n", {"window_size = -2147483649 is outside"});
  expectRejected("window_size: 123456789012345678901234567890\n", {"window_size = 123456789012345678901234567890"});
  expectRejected("sigma: 123456789012345678901234567890\n", {"sigma = 123456789012345678901234567890 is outside"});
}

TEST(ParameterFile, ByteOrderMarkAtTheStartIsSkipped)
{
  TorsoTrackerConfig config = defaultConfig();
  EXPECT_EQ(loadError("\xEF\xBB\xBFsigma: 2.5\n", &config), "");
  EXPECT_DOUBLE_EQ(config.sigma, 2.5);
}

TEST(ParameterFile, DuplicateKeyIsAnErrorNamingBothLines)
{
  expectRejected("sigma: 2.0\nthreshold: 90\nsigma: 3.0\n", {"duplicate key 'sigma' (lines 1 and 3)"});
}

TEST(ParameterFile, DeeplyNestedInputIsAnErrorNotACrash)
{
  expectRejected(std::string(50000, '['), {"nested"});
  expectRejected("sigma: " + std::string(50000, '{'), {"nested"});
  std::string nested_list;
  for (int i = 0; i < 60; ++i)
    nested_list += "- ";
  expectRejected(nested_list + "1\n", {"map"});
}

TEST(ParameterFile, EveryBadEntryIsListedAndNothingIsApplied)
{
  const std::string text = "sigma: .nan\nmax_figures: 1\nthreshold: 300\nnum_segments: 2.5\nrun_quantile: .nan\nfoo: 1\n";
  expectRejected(text, {"sigma = .nan", "threshold = 300", "num_segments = 2.5", "run_quantile = .nan",
                        "unknown parameter 'foo'"});
}

TEST(ParameterFile, BooleansAreReadAsRosparamReadsThem)
{
  TorsoTrackerConfig config = defaultConfig();
  ASSERT_EQ(loadError("use_matching: off\nregression: no\nlabel_parts: False\ndrift_correction: yes\n", &config), "");
  EXPECT_FALSE(config.use_matching);
  EXPECT_FALSE(config.regression);
  EXPECT_FALSE(config.label_parts);
  EXPECT_TRUE(config.drift_correction);
  expectRejected("use_matching: 1\n", {"use_matching = 1 must be true or false"});
  expectRejected("use_matching: true # a comment\nregression: maybe\n", {"regression = 'maybe'"});
}

TEST(ParameterFile, EmptyFileAndCommentsOnlySetNothing)
{
  EXPECT_EQ(loadError(""), "");
  EXPECT_EQ(loadError("# nothing here\n"), "");
}

TEST(ParameterFile, SilhouetteFileFollowsTheSameRules)
{
  const std::string path = writeTemp("silhouette.yaml", "history: 4294967297\nlearning_rate: .nan\nmodel_width: 8\n");
  SilhouetteConfig config = SilhouetteConfig::__getDefault__();
  const std::string error = loadSilhouetteConfigFile(path, &config);
  std::remove(path.c_str());
  EXPECT_NE(error.find("history = 4294967297 is outside"), std::string::npos) << error;
  EXPECT_NE(error.find("learning_rate = .nan must be a finite number"), std::string::npos) << error;
  EXPECT_NE(error.find("model_width = 8 must be 0 or at least 16"), std::string::npos) << error;
  EXPECT_EQ(config.history, SilhouetteConfig::__getDefault__().history);
}

// ---- the silhouette table (cfg/Silhouette.cfg) -------------------------------------------------------

TEST(SilhouetteParameters, EveryRowReachesItsCoreFieldAtMinAndMax)
{
  for (const SilhouetteConfig& config : {SilhouetteConfig::__getMin__(), SilhouetteConfig::__getMax__()})
  {
    const BackgroundSubtractionParams core = toBackgroundParams(config);
#define TT_SILHOUETTE_ROW(name, type, level, def, lo, hi, field) \
  EXPECT_DOUBLE_EQ(paramNumber(core.field), paramNumber(config.name)) << #name;
    TORSO_TRACKER_SILHOUETTE_PARAMS(TT_SILHOUETTE_ROW)
#undef TT_SILHOUETTE_ROW
  }
  SilhouetteConfig automatic = SilhouetteConfig::__getDefault__();
  automatic.learning_rate = -0.4;  // the slider's "automatic" half is the core's -1
  EXPECT_DOUBLE_EQ(toBackgroundParams(automatic).learning_rate, -1.0);
}

TEST(SilhouetteParameters, SilhouetteYamlFileEqualsTheCfgDefaults)
{
  SilhouetteConfig config = SilhouetteConfig::__getMin__();
  ASSERT_EQ(loadSilhouetteConfigFile(std::string(TORSO_TRACKER_SOURCE_DIR) + "/config/silhouette.yaml", &config), "");
  dynamic_reconfigure::Config a, b;
  config.__toMessage__(a);
  SilhouetteConfig::__getDefault__().__toMessage__(b);
  EXPECT_EQ(a, b);
}

// ---- dynamic_reconfigure: what the server reports is what runs ---------------------------------------

TEST(Reconfigure, NanOrInfinityIsSetBackToTheValueInEffectForEveryDoubleParameter)
{
  TorsoTrackerConfig current = defaultConfig();
  current.sigma = 2.0;
  for (const auto& d : TorsoTrackerConfig::__getParamDescriptions__())
  {
    if (d->type != "double")
      continue;
    for (const double v : {std::nan(""), HUGE_VAL, -HUGE_VAL})
    {
      SCOPED_TRACE(d->name + " = " + std::to_string(v));
      TorsoTrackerConfig requested = withValue(current, d, v);
      requested.max_figures = 2;  // a good change in the same request is kept
      const std::vector<std::string> errors = acceptChanges(current, &requested);
      ASSERT_EQ(errors.size(), 1u);
      EXPECT_NE(errors[0].find(d->name + " = "), std::string::npos) << errors[0];
      EXPECT_NE(errors[0].find("keeping " + d->name), std::string::npos) << errors[0];
      EXPECT_TRUE(sameConfig(withValue(requested, d, [&] { boost::any a; d->getValue(current, a); return a; }()),
                             requested));
      EXPECT_EQ(requested.max_figures, 2);
      EXPECT_EQ(validateParams(toPipelineParams(requested)), "");
    }
  }
}

TEST(Reconfigure, TorsoTopBelowTorsoBottomIsKeptAndABrokenPairSetBack)
{
  TorsoTrackerConfig current = defaultConfig();
  TorsoTrackerConfig requested = current;
  requested.torso_top = 0.8;
  const std::vector<std::string> errors = acceptChanges(current, &requested);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("torso_top = 0.8 must be below torso_bottom = 0.48"), std::string::npos) << errors[0];
  EXPECT_DOUBLE_EQ(requested.torso_top, current.torso_top);
  requested.torso_top = 0.3;
  EXPECT_TRUE(acceptChanges(current, &requested).empty());
  EXPECT_DOUBLE_EQ(requested.torso_top, 0.3);
}

TEST(Reconfigure, ValidChangesPassUntouched)
{
  for (const auto& d : TorsoTrackerConfig::__getParamDescriptions__())
  {
    TorsoTrackerConfig requested = withValue(defaultConfig(), d, nudged(d));
    const TorsoTrackerConfig asked = requested;
    EXPECT_TRUE(acceptChanges(defaultConfig(), &requested).empty()) << d->name;
    EXPECT_TRUE(sameConfig(requested, asked)) << d->name;
  }
}

// ---- frame processor -----------------------------------------------------------------------------

TEST(FrameProcessor, EverySupportedEncodingProducesAMessageWithTheHeader)
{
  FrameProcessor processor;
  uint32_t seq = 0;
  for (const std::string& encoding : supportedEncodings())
  {
    SCOPED_TRACE(encoding);
    sensor_msgs::Image image = toImageMsg(drawFigure(), encoding);
    image.header.seq = ++seq;
    image.header.stamp = ros::Time(100 + seq, 0);
    const ProcessedFrame frame = processor.process(image, true);
    ASSERT_TRUE(frame.ok) << frame.error;
    EXPECT_EQ(frame.torso.header.seq, seq);
    EXPECT_EQ(frame.torso.header.stamp, image.header.stamp);
    EXPECT_EQ(frame.torso.header.frame_id, "camera");
    EXPECT_FALSE(frame.torso.segments.empty());  // a figure is segmented
    EXPECT_GE(frame.torso.confidence, 0.f);
    EXPECT_LE(frame.torso.confidence, 1.f);
    ASSERT_FALSE(frame.debug.empty());
    EXPECT_EQ(frame.debug.type(), CV_8UC3);
  }
  EXPECT_EQ(processor.counters().in, supportedEncodings().size());
  EXPECT_EQ(processor.counters().out, supportedEncodings().size());
  EXPECT_EQ(processor.counters().dropped, 0u);
}

TEST(FrameProcessor, EmptyFrameStillGivesAMessageWithoutTorso)
{
  FrameProcessor processor;
  const ProcessedFrame frame = processor.process(toImageMsg(cv::Mat::zeros(120, 160, CV_8UC1), enc::MONO8), false);
  ASSERT_TRUE(frame.ok) << frame.error;
  EXPECT_EQ(frame.torso.box.width, 0u);
  EXPECT_EQ(frame.torso.box.height, 0u);
  EXPECT_EQ(frame.torso.confidence, 0.f);
  EXPECT_EQ(frame.torso.torso_segment, -1);
  EXPECT_TRUE(frame.torso.segments.empty());
  EXPECT_TRUE(frame.debug.empty());  // not asked for
}

TEST(FrameProcessor, BadImagesAreDroppedAndCountedAndTheNextGoodOneWorks)
{
  FrameProcessor processor;
  sensor_msgs::Image bad = toImageMsg(drawFigure(), enc::MONO8);
  bad.encoding = enc::TYPE_32FC1;
  EXPECT_FALSE(processor.process(bad, true).ok);
  bad = toImageMsg(drawFigure(), enc::MONO8);
  bad.data.resize(10);
  const ProcessedFrame dropped = processor.process(bad, true);
  EXPECT_FALSE(dropped.ok);
  EXPECT_NE(dropped.error.find("data size"), std::string::npos);
  EXPECT_TRUE(processor.process(toImageMsg(drawFigure(), enc::MONO8), false).ok);
  EXPECT_EQ(processor.counters().in, 3u);
  EXPECT_EQ(processor.counters().dropped, 2u);
  EXPECT_EQ(processor.counters().out, 1u);
}

TEST(FrameProcessor, TimeGoingBackwardsResetsOnce)
{
  FrameProcessor processor;
  sensor_msgs::Image image = toImageMsg(drawFigure(), enc::MONO8);
  for (double t : {10.0, 10.1, 10.2})
  {
    image.header.stamp.fromSec(t);
    EXPECT_FALSE(processor.process(image, false).time_reset) << t;
  }
  image.header.stamp.fromSec(10.2);  // the same stamp again is not backwards
  EXPECT_FALSE(processor.process(image, false).time_reset);
  image.header.stamp.fromSec(5.0);
  const ProcessedFrame looped = processor.process(image, false);
  EXPECT_TRUE(looped.time_reset);
  EXPECT_TRUE(looped.ok);
  image.header.stamp.fromSec(5.1);
  EXPECT_FALSE(processor.process(image, false).time_reset);
}

TEST(FrameProcessor, InvalidParametersAreRefusedAndTheOldOnesKept)
{
  FrameProcessor processor;
  PipelineParams bad;
  bad.sampling.spacing = -1.0;
  bad.tracker.window_size = 0;
  bad.preprocess.threshold = -5;
  EXPECT_FALSE(processor.setParams(bad).empty());
  EXPECT_EQ(processor.params().preprocess.threshold, PipelineParams().preprocess.threshold);
  EXPECT_TRUE(processor.process(toImageMsg(drawFigure(), enc::MONO8), false).ok);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
