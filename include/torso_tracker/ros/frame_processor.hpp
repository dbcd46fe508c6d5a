// One input image -> one TorsoStamped and one TorsoArray, shared by the nodelet and track_bag so both run the same code.
#pragma once

#include <torso_tracker/debug_drawing.hpp>
#include <torso_tracker/pipeline.hpp>
#include <torso_tracker/ros/image_input.hpp>
#include <torso_tracker/ros/msgs.hpp>
#include <torso_tracker/stamp_order.hpp>

#include <sensor_msgs/Image.h>

#include <cstdint>
#include <string>

namespace torso_tracker
{

struct ProcessedFrame
{
  bool ok = false;          ///< false: the frame was dropped, `error` says why, nothing else is set
  std::string error;
  bool time_reset = false;  ///< the stamp went backwards: the pipeline was reset before this frame
  TorsoStamped torso;       ///< the primary figure; header copied from the image
  TorsoArray torsos;        ///< every tracked figure (thesis 6.3.1); header copied from the image
  cv::Mat debug;            ///< CV_8UC3 bgr debug drawing, only when asked for
  std::string debug_error;  ///< why `debug` is empty although it was asked for
  /// With setRecordFeatures(true): per figure (every live track) its confidence features (issue 14).
  struct FigureFeatures
  {
    int track_id = 0;
    bool primary = false, confirmed = false, valid = false;
    std::string state, source;
    cv::Rect2f box, figure_box;
    float confidence = 0.f, area_confidence = 0.f;
    ConfidenceFeatures x{};
  };
  std::vector<FigureFeatures> features;
};

struct FrameCounters
{
  uint64_t in = 0;       ///< images received
  uint64_t out = 0;      ///< TorsoStamped produced
  uint64_t dropped = 0;  ///< images refused (encoding, malformed, core error)
  uint64_t with_torso = 0;
  uint64_t tracks = 0;   ///< highest track id published on torsos (ids count up from 1)
  double confidence_sum = 0.0;  ///< over all produced frames (no-torso frames count as 0)
  double meanConfidence() const { return out > 0 ? confidence_sum / static_cast<double>(out) : 0.0; }
};

/// Not thread-safe: the caller serialises process() / setParams() / reset().
class FrameProcessor
{
public:
  explicit FrameProcessor(const PipelineParams& params = PipelineParams());

  /// Validated by the core; on error the previous parameters stay and the error is returned.
  std::string setParams(const PipelineParams& params);
  const PipelineParams& params() const { return pipeline_.params(); }

  /// Never throws. Converts the image (see imageToMask), resets the pipeline if the stamp is earlier than
  /// the previous frame's, runs the core and builds the message.
  /// `colour`: the camera image the silhouette was made from (BGR, its size), for the figures' colours (the
  /// camera path offline); empty: none.
  ProcessedFrame process(const sensor_msgs::Image& image, bool want_debug, const cv::Mat& colour = cv::Mat());

  void reset();
  const FrameCounters& counters() const { return counters_; }
  /// Fill ProcessedFrame::features (off by default: it costs a copy per figure).
  void setRecordFeatures(bool on) { record_features_ = on; }

private:
  void trimAfterLargeFrame(size_t image_bytes);

  Pipeline pipeline_;
  DebugDrawer debug_drawer_;  ///< keeps the debug image's buffer and legend from frame to frame
  FrameCounters counters_;
  bool record_features_ = false;
  StampOrder<ros::Time> stamps_;
  int frames_since_large_ = -1;  ///< frames since one of more than kLargeFrameBytes, -1: none yet
};

}  // namespace torso_tracker
