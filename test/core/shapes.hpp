// Synthetic silhouettes shared by the core tests.
#pragma once

#include <opencv2/imgproc.hpp>

namespace torso_tracker
{
namespace test
{
/// Stick figure: ellipse torso 56x90 centred at (cx, cy), head, neck, two arms, two legs.
inline cv::Mat stickFigure(int cx = 160, int cy = 110, cv::Size size = cv::Size(320, 240))
{
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  const cv::Point c(cx, cy);
  cv::ellipse(m, c, cv::Size(28, 45), 0, 0, 360, 255, cv::FILLED);
  cv::circle(m, c + cv::Point(0, -60), 14, 255, cv::FILLED);
  cv::line(m, c + cv::Point(0, -50), c + cv::Point(0, -40), 255, 10);
  cv::line(m, c + cv::Point(-22, -30), c + cv::Point(-60, 10), 255, 11);
  cv::line(m, c + cv::Point(22, -30), c + cv::Point(60, 10), 255, 11);
  cv::line(m, c + cv::Point(-12, 35), c + cv::Point(-30, 105), 255, 15);
  cv::line(m, c + cv::Point(12, 35), c + cv::Point(30, 105), 255, 15);
  return m;
}

/// Two discs of radius 40 joined by an 80x16 bar.
inline cv::Mat dumbbell()
{
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::circle(m, {90, 120}, 40, 255, cv::FILLED);
  cv::circle(m, {230, 120}, 40, 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(120, 112, 80, 16), 255, cv::FILLED);
  return m;
}
}  // namespace test
}  // namespace torso_tracker
