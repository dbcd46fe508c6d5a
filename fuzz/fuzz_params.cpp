// libFuzzer harness: random bytes as a parameter file (track_bag --params / --silhouette-params).
// The reader must never crash, and its answer must hold: a file it accepts gives parameters the core
// accepts (in range, finite, torso_top < torso_bottom); a file it refuses leaves the config untouched.
#include <torso_tracker/ros/parameters.hpp>

#include <dynamic_reconfigure/Config.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace
{
template <typename Config>
bool same(const Config& a, const Config& b)
{
  dynamic_reconfigure::Config ma, mb;
  a.__toMessage__(ma);
  b.__toMessage__(mb);
  return ma == mb;
}

const std::string& path()
{
  static const std::string p = "/dev/shm/torso_tracker_fuzz_params_" + std::to_string(::getpid()) + ".yaml";
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  {
    std::ofstream f(path(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  using torso_tracker::SilhouetteConfig;
  using torso_tracker::TorsoTrackerConfig;
  TorsoTrackerConfig config = torso_tracker::defaultConfig();
  if (torso_tracker::loadConfigFile(path(), &config).empty())
  {
    if (!torso_tracker::validateParams(torso_tracker::toPipelineParams(config)).empty())
      std::abort();  // accepted what the core refuses
  }
  else if (!same(config, torso_tracker::defaultConfig()))
  {
    std::abort();  // a refused file changed something
  }
  SilhouetteConfig silhouette = SilhouetteConfig::__getDefault__();
  if (torso_tracker::loadSilhouetteConfigFile(path(), &silhouette).empty())
  {
    if (!torso_tracker::validateBackgroundParams(torso_tracker::toBackgroundParams(silhouette)).empty())
      std::abort();
  }
  else if (!same(silhouette, SilhouetteConfig::__getDefault__()))
  {
    std::abort();
  }
  return 0;
}
