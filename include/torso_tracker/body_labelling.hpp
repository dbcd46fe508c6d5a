// Full-body labelling (thesis 6.1): a location confidence per body part (equation 6.1) beside the
// torso's area confidence, and segment integration (6.1.2): every segment is matched to a tracked body
// part by location and area together, not by its rank in the area list, with the initialisation
// constraints of 6.1.3 (an upright figure: the head above the torso, legs below, arms beside).
#pragma once

#include <torso_tracker/types.hpp>

#include <array>
#include <deque>
#include <string>

namespace torso_tracker
{

struct LabellingParams
{
  int window_size = 7;     ///< back window of each part's locations (frames)
  double tolerance = 2.0;  ///< t of equation 6.1, in standard deviations
};

/// Location confidence, equation 6.1: 1 - SEM / mu when |l - mu| <= t sigma, else 0, with 2-D locations read
/// as distances from the window's mean location: l is the new location's, mu and sigma are the mean and the
/// RMS of the window's (both floored at `floor`, so a part that keeps still is not rejected for jitter).
double locationConfidence(const cv::Point2f& location, const std::deque<cv::Point2f>& window, double tolerance,
                          double floor);

class BodyLabeller
{
public:
  /// Each limb has its own window (pooling both arms would put the "arm" location inside the torso).
  enum Part
  {
    Head = 0,
    LeftArm,
    RightArm,
    LeftLeg,
    RightLeg,
    kParts
  };
  static const char* name(Part p);

  explicit BodyLabeller(const LabellingParams& params = LabellingParams()) : params_(params) {}
  void setParams(const LabellingParams& params);
  void reset();

  /// Sets Segment::label of every segment: "torso" for the torso's segment, "head", "arm", "leg", or ""
  /// when unsure. With segment links (Segmentation::links) the labels come from the branches of the segment
  /// graph off the torso; without, from each segment's location relative to the torso box (6.1.2-6.1.3).
  void label(Segmentation& segmentation, const TorsoEstimate& torso);

private:
  static int torsoSegment(const Segmentation& segmentation, const TorsoEstimate& torso);
  bool labelBranches(Segmentation& segmentation, int torso_index);
  void labelByLocation(Segmentation& segmentation, const TorsoEstimate& torso, int torso_index);

  LabellingParams params_;
  std::array<std::deque<cv::Point2f>, kParts> window_;  ///< relative locations of each part
};

}  // namespace torso_tracker
