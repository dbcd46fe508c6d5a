// The debug image (drawn while /debug_image is subscribed): its size, its content, and the kept buffer.
#include <torso_tracker/debug_drawing.hpp>

#include "shapes.hpp"

#include <gtest/gtest.h>

using namespace torso_tracker;

namespace
{
FrameResult tracked(const cv::Mat& frame)
{
  Pipeline pipeline;
  FrameResult r;
  for (int i = 0; i < 5; ++i)
    r = pipeline.process(frame, i / 30.0);
  return r;
}
}  // namespace

TEST(DebugDrawing, ImageIsBgrAtTwiceA320x240Frame_WithTheFiguresFillsAndTheGreenTorsoBox)
{
  const cv::Mat frame = test::stickFigure();
  const FrameResult r = tracked(frame);
  ASSERT_TRUE(r.torso.valid);
  const cv::Mat img = drawDebugImage(frame, r);
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.size(), cv::Size(640, 480));
  // A pixel inside the torso is the blend of the dim silhouette and a segment colour, not the grey backdrop.
  const cv::Vec3b inside = img.at<cv::Vec3b>(2 * 130, 2 * 160);
  EXPECT_FALSE(inside[0] == inside[1] && inside[1] == inside[2]) << inside;
  // The confident torso box is drawn green on its top edge.
  const cv::Rect box(cvRound(r.torso.box.x * 2), cvRound(r.torso.box.y * 2), cvRound(r.torso.box.width * 2),
                     cvRound(r.torso.box.height * 2));
  EXPECT_EQ(img.at<cv::Vec3b>(box.y, box.x + box.width / 2), cv::Vec3b(0, 255, 0));
  // Far from the figure and the legend the backdrop stays black.
  EXPECT_EQ(img.at<cv::Vec3b>(10, 10), cv::Vec3b(0, 0, 0));
}

TEST(DebugDrawing, DrawerGivesTheSameImageAsTheFreeFunctionFrameAfterFrame)
{
  DebugDrawer drawer;
  Pipeline pipeline;
  for (int i = 0; i < 6; ++i)
  {
    const cv::Mat frame = test::stickFigure(140 + 4 * i);
    const FrameResult r = pipeline.process(frame, i / 30.0);
    const cv::Mat a = drawDebugImage(frame, r);
    const cv::Mat& b = drawer.draw(frame, r);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "frame " << i;
  }
}

TEST(DebugDrawing, DrawerReusesItsImageButNeverOneTheCallerStillHolds)
{
  DebugDrawer drawer;
  const cv::Mat frame = test::stickFigure();
  const FrameResult r = tracked(frame);
  const uchar* first = drawer.draw(frame, r).data;
  EXPECT_EQ(drawer.draw(frame, r).data, first) << "no allocation once the size is known";
  const cv::Mat held = drawer.draw(frame, r);  // the caller keeps this one (e.g. an image still to publish)
  const cv::Mat copy = held.clone();
  const cv::Mat empty_frame = cv::Mat::zeros(frame.size(), CV_8UC1);
  const cv::Mat& next = drawer.draw(empty_frame, FrameResult());
  EXPECT_NE(next.data, held.data);
  EXPECT_EQ(cv::norm(held, copy, cv::NORM_INF), 0.0) << "the held image was drawn over";
}

TEST(DebugDrawing, TinyAndWideImagesAreDrawnWithoutThrowing)
{
  DebugDrawer drawer;
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(3, 200), cv::Size(400, 20), cv::Size(1280, 960)})
  {
    const cv::Mat frame = cv::Mat::zeros(size, CV_8UC1);
    FrameResult r;
    r.error = "a long refusal text that is wider than the legend's box at this size";
    EXPECT_NO_THROW(drawer.draw(frame, r)) << size;
    EXPECT_FALSE(drawer.draw(frame, r).empty());
  }
}
