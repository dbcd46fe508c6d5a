// dynamic_reconfigure config <-> core parameters, and the YAML parameter file of track_bag.
#pragma once

#include <torso_tracker/TorsoTrackerConfig.h>
#include <torso_tracker/pipeline.hpp>

#include <string>

namespace torso_tracker
{

PipelineParams toPipelineParams(const TorsoTrackerConfig& config);
/// Writes the core parameters into `config`, leaving its other fields as they are.
void toConfig(const PipelineParams& params, TorsoTrackerConfig* config);

/// The cfg defaults (the same values as config/default.yaml).
TorsoTrackerConfig defaultConfig();

/// Reads a YAML file with the keys of config/default.yaml into `config` (keys not in the file keep
/// their value; keys of the ROS layer such as queue_size are ignored). Unknown keys, wrong types and
/// values outside the cfg ranges are errors. Returns an empty string on success, else the reason.
std::string loadConfigFile(const std::string& path, TorsoTrackerConfig* config);

}  // namespace torso_tracker
