// dynamic_reconfigure config <-> core parameters, and the YAML parameter file of track_bag.
#pragma once

#include <torso_tracker/SilhouetteConfig.h>
#include <torso_tracker/TorsoTrackerConfig.h>
#include <torso_tracker/background_subtraction.hpp>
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

/// The camera front end's parameters (cfg/Silhouette.cfg) as the core's.
BackgroundSubtractionParams toBackgroundParams(const SilhouetteConfig& config);

/// Reads a YAML file with the keys of config/silhouette.yaml into `config`, with the rules of loadConfigFile.
std::string loadSilhouetteConfigFile(const std::string& path, SilhouetteConfig* config);

}  // namespace torso_tracker
