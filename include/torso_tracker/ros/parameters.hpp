// dynamic_reconfigure config <-> core parameters, and the checks every parameter passes on its way in: a
// YAML file (track_bag --params), the parameter server (launch files, rosparam) and dynamic_reconfigure.
// What a parameter is (type, range, default, level, core field) is written once, in cfg/TorsoTracker.cfg.
#pragma once

#include <torso_tracker/DepthSilhouetteConfig.h>
#include <torso_tracker/TorsoPositionConfig.h>
#include <torso_tracker/torso_position.hpp>
#include <torso_tracker/SilhouetteConfig.h>
#include <torso_tracker/TorsoTrackerConfig.h>
#include <torso_tracker/background_subtraction.hpp>
#include <torso_tracker/depth_silhouette.hpp>
#include <torso_tracker/pipeline.hpp>

#include <ros/node_handle.h>

#include <set>
#include <string>
#include <vector>

namespace torso_tracker
{

/// Both directions follow the one table (cfg/TorsoTracker.cfg, its core-field column).
PipelineParams toPipelineParams(const TorsoTrackerConfig& config);
/// Writes the core parameters into `config`, leaving its other fields as they are.
void toConfig(const PipelineParams& params, TorsoTrackerConfig* config);

/// The cfg defaults (the same values as config/default.yaml).
TorsoTrackerConfig defaultConfig();

/// Keys of config/default.yaml and config/silhouette.yaml that only the nodelets read (once, at start).
const std::set<std::string>& rosLayerKeys();

/// One value as a YAML file or the parameter server gave it, before it is checked.
struct RawParam
{
  enum class Kind
  {
    Bool,
    Int,
    Double,
    String,
    Other
  };
  Kind kind = Kind::Other;
  bool boolean = false;
  long long integer = 0;
  bool integer_fits = true;  ///< false: an integer literal beyond 64 bits
  double real = 0.0;
  std::string text;          ///< as written (numbers print as given, never wrapped)
};

/// Checks one value against the cfg's row of `key` (known key, type, range, finite) and sets it in `config`.
/// Empty on success, else "key = value ..." saying what is wrong; `config` is then unchanged.
std::string setChecked(const std::string& key, const RawParam& value, TorsoTrackerConfig* config);
std::string setChecked(const std::string& key, const RawParam& value, SilhouetteConfig* config);

/// Reads a YAML file with the keys of config/default.yaml into `config` (keys not in the file keep
/// their value; keys of the ROS layer such as queue_size are ignored). All or nothing: every bad entry
/// (unknown or duplicate key, wrong type, outside the cfg range, not finite, a broken rule between two
/// parameters, a file that is no YAML map) is listed in the returned error and `config` is unchanged.
std::string loadConfigFile(const std::string& path, TorsoTrackerConfig* config);

/// Reads a YAML file with the keys of config/silhouette.yaml into `config`, with the rules of loadConfigFile.
std::string loadSilhouetteConfigFile(const std::string& path, SilhouetteConfig* config);

/// The start of a nodelet: checks every parameter in `nh`'s namespace (as a launch file or rosparam left
/// it) like a file entry. A good value is taken into `config`; a bad one is rejected alone (the value of
/// `config` stays) and named in the returned errors. Then writes `config` back to the parameter server, so
/// what rosparam and dynamic_reconfigure report is what runs.
std::vector<std::string> readParamServer(const ros::NodeHandle& nh, TorsoTrackerConfig* config);
std::vector<std::string> readParamServer(const ros::NodeHandle& nh, SilhouetteConfig* config);

/// A dynamic_reconfigure request (already clamped by the server): every changed value that is not finite,
/// and both sides of a broken rule between parameters, are set back to `current`; returns why each was.
std::vector<std::string> acceptChanges(const TorsoTrackerConfig& current, TorsoTrackerConfig* requested);
std::vector<std::string> acceptChanges(const SilhouetteConfig& current, SilhouetteConfig* requested);

/// The camera front end's parameters (cfg/Silhouette.cfg) as the core's.
BackgroundSubtractionParams toBackgroundParams(const SilhouetteConfig& config);

/// The depth front end's table (cfg/DepthSilhouette.cfg): the same checks as the silhouette table's.
std::string setChecked(const std::string& key, const RawParam& value, DepthSilhouetteConfig* config);
std::vector<std::string> readParamServer(const ros::NodeHandle& nh, DepthSilhouetteConfig* config);
std::vector<std::string> acceptChanges(const DepthSilhouetteConfig& current, DepthSilhouetteConfig* requested);
DepthSilhouetteParams toDepthSilhouetteParams(const DepthSilhouetteConfig& config);

/// The torso in 3-D's table (cfg/TorsoPosition.cfg), read once at the start of torso_position.
std::vector<std::string> readParamServer(const ros::NodeHandle& nh, TorsoPositionConfig* config);
TorsoPositionParams toTorsoPositionParams(const TorsoPositionConfig& config);
/// A YAML map of the TorsoPosition.cfg keys into *config (the same checks as loadConfigFile; *config is left
/// alone on an error): config/depth_position.yaml, the depth path's values (track_bag --depth-topic).
std::string loadPositionConfigFile(const std::string& path, TorsoPositionConfig* config);

}  // namespace torso_tracker
