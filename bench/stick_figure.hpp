// The stick figure of the benchmarks and the latency probe: the same frames wherever time is measured.
#pragma once

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace torso_tracker
{
namespace bench
{
/// Drawn at the scale of the frame (the 320x240 one has a 56x90 torso), `dx` px to the right at 320x240 scale.
inline cv::Mat stickFigure(cv::Size size, int dx = 0)
{
  const double s = size.width / 320.0;
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  const auto P = [&](double x, double y) { return cv::Point(cvRound((x + dx) * s), cvRound(y * s)); };
  const auto T = [&](double t) { return std::max(1, cvRound(t * s)); };
  cv::ellipse(m, P(160, 110), cv::Size(T(28), T(45)), 0, 0, 360, 255, cv::FILLED);
  cv::circle(m, P(160, 50), T(14), 255, cv::FILLED);
  cv::line(m, P(160, 60), P(160, 70), 255, T(10));
  cv::line(m, P(138, 80), P(100, 120), 255, T(11));
  cv::line(m, P(182, 80), P(220, 120), 255, T(11));
  cv::line(m, P(148, 145), P(130, 215), 255, T(15));
  cv::line(m, P(172, 145), P(190, 215), 255, T(15));
  return m;
}

/// BM_SeveralPeople's frame: eight 160x120 stick figures in two rows on a 640x480 frame.
inline cv::Mat severalPeople()
{
  cv::Mat frame = cv::Mat::zeros(480, 640, CV_8UC1);
  for (int k = 0; k < 8; ++k)
  {
    cv::Mat tile = frame(cv::Rect((k % 4) * 160, (k / 4) * 240 + 60, 160, 120));
    cv::bitwise_or(tile, stickFigure(cv::Size(160, 120)), tile);
  }
  return frame;
}
}  // namespace bench
}  // namespace torso_tracker
