// Depth frames of the benchmarks: a wall at 4 m with noise and holes, the stick figure at 2.5 m walking.
#pragma once

#include "stick_figure.hpp"

#include <opencv2/core.hpp>

#include <limits>
#include <vector>

namespace torso_tracker
{
namespace bench
{
/// `n` CV_16UC1 (millimetre) frames at `size` (2 % of the pixels without a return), or the same in metres
/// as CV_32FC1 (holes: 0 in even frames, NaN in odd ones) when `metres`; the empty wall without `figure`.
inline std::vector<cv::Mat> depthFrames(cv::Size size, int n = 16, bool metres = false, bool figure = true)
{
  cv::RNG rng(7);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < n; ++i)
  {
    cv::Mat noise(size, CV_16SC1), depth(size, CV_16UC1, cv::Scalar(4000));
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar(0), cv::Scalar(20));
    depth += noise;
    if (figure)
      depth.setTo(cv::Scalar(2500), stickFigure(size, i - n / 2));
    cv::Mat holes(size, CV_8UC1);
    rng.fill(holes, cv::RNG::UNIFORM, 0, 100);
    holes = holes < 2;
    depth.setTo(cv::Scalar(0), holes);
    if (metres)
    {
      cv::Mat m;
      depth.convertTo(m, CV_32FC1, 0.001);
      if (i % 2)
        m.setTo(cv::Scalar(std::numeric_limits<float>::quiet_NaN()), holes);
      depth = m;
    }
    frames.push_back(depth);
  }
  return frames;
}
}  // namespace bench
}  // namespace torso_tracker
