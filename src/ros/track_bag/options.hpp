// track_bag's command line: the usage text, the options and their parser.
#pragma once

#include <cstdint>
#include <string>

namespace torso_tracker
{
namespace track_bag
{

extern const char* const kUsage;

struct Options
{
  std::string input, output, topic = "/silhouette", params, frame_id = "camera", silhouette_params;
  std::string features, confidence_model;  // issue 14
  std::string depth_topic, camera_info_topic, position_params;  // issue 18
  double fps = 30.0, start = 0.0;
  bool fps_given = false, start_given = false, topic_given = false;
  bool debug = false, quiet = false, help = false, camera = false, keep_partial = false;
  int prime = -1;         ///< -1: init_frames of the front end's parameters
  int64_t max_frames = -1;
};

/// Returns an empty string or what is wrong with the arguments.
std::string parseArgs(int argc, char** argv, Options* opt);

}  // namespace track_bag
}  // namespace torso_tracker
