// track_bag --features: one CSV row per frame and figure with the confidence features (issue 14), for
// scripts/fit_confidence.
#pragma once

#include <torso_tracker/ros/frame_processor.hpp>

#include <fstream>
#include <string>

namespace torso_tracker
{

class FeatureCsv
{
public:
  /// Opens (truncates) the file and writes the header; empty string or what went wrong.
  std::string open(const std::string& path);
  bool isOpen() const { return out_.is_open(); }
  /// Columns: seq, stamp, track_id, primary, track_confirmed, valid, state, source, box x/y/w/h, figure box x/y/w/h,
  /// confidence, thesis_confidence (the area confidence), then every feature of confidenceFeatureNames().
  void write(uint32_t seq, double stamp, const ProcessedFrame& frame);
  void close() { out_.close(); }

private:
  std::ofstream out_;
};

}  // namespace torso_tracker
