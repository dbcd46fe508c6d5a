#include <torso_tracker/ros/parameters.hpp>

#include <torso_tracker/DepthSilhouetteParams.h>
#include <torso_tracker/SilhouetteParams.h>
#include <torso_tracker/TorsoPositionParams.h>
#include <torso_tracker/TorsoTrackerParams.h>

#include <dynamic_reconfigure/Config.h>
#include <ros/ros.h>

#include <yaml-cpp/yaml.h>

#include <boost/any.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <type_traits>

namespace torso_tracker
{
namespace
{
// cfg field <-> core field of one table row (enums are ints in the cfg).
template <typename From, typename To>
void assign(const From& from, To* to)
{
  if constexpr (std::is_enum_v<From>)
    *to = static_cast<To>(static_cast<int>(from));
  else
    *to = static_cast<To>(from);
}
}  // namespace

PipelineParams toPipelineParams(const TorsoTrackerConfig& config)
{
  PipelineParams params;
#define TT_TO_CORE(name, type, level, def, lo, hi, field) assign(config.name, &params.field);
  TORSO_TRACKER_PARAMS(TT_TO_CORE)
#undef TT_TO_CORE
  return params;
}

void toConfig(const PipelineParams& params, TorsoTrackerConfig* config)
{
#define TT_TO_CFG(name, type, level, def, lo, hi, field) assign(params.field, &config->name);
  TORSO_TRACKER_PARAMS(TT_TO_CFG)
#undef TT_TO_CFG
}

TorsoTrackerConfig defaultConfig()
{
  return TorsoTrackerConfig::__getDefault__();
}

const std::set<std::string>& rosLayerKeys()
{
  static const std::set<std::string> keys = {"queue_size", "lazy", "confidence_model", "image_transport", "use_colour"};
  return keys;
}

namespace
{
std::string fmt(double v)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", v);
  return text;
}

template <typename T, typename Desc, typename Config>
T describedValue(const Desc& desc, const Config& config)
{
  boost::any value;
  desc->getValue(config, value);
  return boost::any_cast<T>(value);
}

template <typename Config>
typename Config::AbstractParamDescriptionConstPtr findDescription(const std::string& key)
{
  for (const auto& d : Config::__getParamDescriptions__())
    if (d->name == key)
      return d;
  return nullptr;
}

std::string quoted(const RawParam& v)
{
  return v.kind == RawParam::Kind::String ? "'" + v.text + "'" : v.text;
}

// The checked number of a double row, or the reason it is none.
std::string checkedDouble(const std::string& key, const RawParam& v, double lo, double hi, double* out)
{
  const std::string range = "[" + fmt(lo) + ", " + fmt(hi) + "]";
  if (v.kind == RawParam::Kind::Int)
  {
    if (!v.integer_fits)
      return key + " = " + v.text + " is outside " + range;
    *out = static_cast<double>(v.integer);
  }
  else if (v.kind == RawParam::Kind::Double)
  {
    *out = v.real;
  }
  else
  {
    return key + " = " + quoted(v) + " must be a number";
  }
  if (!std::isfinite(*out))
    return key + " = " + v.text + " must be a finite number in " + range;
  if (*out < lo || *out > hi)
    return key + " = " + v.text + " is outside " + range;
  return {};
}

// Compared as 64-bit integers: 4294967496 is not 200, 2147483648 not -2147483648.
std::string checkedInt(const std::string& key, const RawParam& v, int lo, int hi, int* out)
{
  if (v.kind != RawParam::Kind::Int)
    return key + " = " + quoted(v) + " must be an integer";
  if (!v.integer_fits || v.integer < lo || v.integer > hi)
    return key + " = " + v.text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  *out = static_cast<int>(v.integer);
  return {};
}

template <typename Config>
std::string setCheckedIn(const std::string& key, const RawParam& v, Config* config)
{
  const auto desc = findDescription<Config>(key);
  if (!desc)
    return "unknown parameter '" + key + "'";
  const Config& min = Config::__getMin__();
  const Config& max = Config::__getMax__();
  dynamic_reconfigure::Config update;
  std::string error;
  if (desc->type == "double")
  {
    dynamic_reconfigure::DoubleParameter p;
    p.name = key;
    error = checkedDouble(key, v, describedValue<double>(desc, min), describedValue<double>(desc, max), &p.value);
    update.doubles.push_back(p);
  }
  else if (desc->type == "int")
  {
    dynamic_reconfigure::IntParameter p;
    p.name = key;
    error = checkedInt(key, v, describedValue<int>(desc, min), describedValue<int>(desc, max), &p.value);
    update.ints.push_back(p);
  }
  else if (desc->type == "bool")
  {
    dynamic_reconfigure::BoolParameter p;
    p.name = key;
    p.value = v.boolean;
    if (v.kind != RawParam::Kind::Bool)
      error = key + " = " + quoted(v) + " must be true or false";
    update.bools.push_back(p);
  }
  else
  {
    error = "parameter '" + key + "' has unsupported type " + desc->type;
  }
  if (error.empty())
    desc->fromMessage(update, *config);
  return error;
}

// ---- rules a range cannot express (torso_top < torso_bottom, model_width 0 or >= 16) ----------------

std::string ruleError(const TorsoTrackerConfig& config, std::vector<std::string>* involved)
{
  return crossFieldError(toPipelineParams(config), involved);
}

std::string ruleError(const SilhouetteConfig& config, std::vector<std::string>* involved)
{
  if (config.model_width == 0 || config.model_width >= 16)
    return {};
  *involved = {"model_width"};
  return "model_width = " + std::to_string(config.model_width) + " must be 0 or at least 16";
}

std::string ruleError(const DepthSilhouetteConfig& config, std::vector<std::string>* involved)
{
  if (config.min_range < config.max_range)
    return {};
  *involved = {"min_range", "max_range"};
  return "min_range = " + fmt(config.min_range) + " must be less than max_range = " + fmt(config.max_range);
}

std::string ruleError(const TorsoPositionConfig&, std::vector<std::string>*) { return {}; }

// Sets the named fields of `config` back to their values in `from`.
template <typename Config>
void restore(const std::vector<std::string>& names, const Config& from, Config* config)
{
  for (const std::string& name : names)
  {
    const auto desc = findDescription<Config>(name);
    dynamic_reconfigure::Config msg;
    desc->toMessage(msg, from);
    desc->fromMessage(msg, *config);
  }
}

// ---- YAML files (yaml-cpp, as rosparam's C++ side) -------------------------------------------------

bool isYamlBool(const std::string& s, bool* value)
{
  // YAML 1.1, as PyYAML (rosparam, roslaunch) reads it.
  static const std::set<std::string> yes = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const std::set<std::string> no = {"false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"};
  *value = yes.count(s) != 0;
  return *value || no.count(s) != 0;
}

bool isYamlSpecialDouble(const std::string& s, double* value)
{
  static const std::set<std::string> nan = {".nan", ".NaN", ".NAN"};
  static const std::set<std::string> inf = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"};
  static const std::set<std::string> minus_inf = {"-.inf", "-.Inf", "-.INF"};
  if (nan.count(s))
    *value = std::nan("");
  else if (inf.count(s))
    *value = HUGE_VAL;
  else if (minus_inf.count(s))
    *value = -HUGE_VAL;
  else
    return false;
  return true;
}

// [-+]?[0-9]+
bool isIntegerLiteral(const std::string& s)
{
  const size_t start = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  return s.size() > start && std::all_of(s.begin() + start, s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// [-+]?(digits[.digits]|.digits)([eE][-+]?digits)?, digits on at least one side of the point.
bool isRealLiteral(const std::string& s)
{
  const auto digits = [&s](size_t* i) {
    const size_t from = *i;
    while (*i < s.size() && s[*i] >= '0' && s[*i] <= '9')
      ++*i;
    return *i > from;
  };
  size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  bool mantissa = digits(&i);
  if (i < s.size() && s[i] == '.')
  {
    ++i;
    mantissa = digits(&i) || mantissa;
  }
  if (!mantissa)
    return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E'))
  {
    ++i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+'))
      ++i;
    if (!digits(&i))
      return false;
  }
  return i == s.size();
}

RawParam fromYamlScalar(const YAML::Node& node)
{
  RawParam v;
  v.text = node.Scalar();
  if (node.Tag() == "!")  // quoted: a string whatever it looks like
  {
    v.kind = RawParam::Kind::String;
    return v;
  }
  const std::string& s = v.text;
  if (isYamlBool(s, &v.boolean))
  {
    v.kind = RawParam::Kind::Bool;
  }
  else if (isIntegerLiteral(s))
  {
    v.kind = RawParam::Kind::Int;
    errno = 0;
    v.integer = std::strtoll(s.c_str(), nullptr, 10);
    v.integer_fits = errno != ERANGE;
  }
  else if (isRealLiteral(s))
  {
    v.kind = RawParam::Kind::Double;
    v.real = std::strtod(s.c_str(), nullptr);  // beyond double: +-inf, refused as not finite
  }
  else if (isYamlSpecialDouble(s, &v.real))
  {
    v.kind = RawParam::Kind::Double;
  }
  else
  {
    v.kind = RawParam::Kind::String;
  }
  return v;
}

RawParam fromYaml(const YAML::Node& node)
{
  if (node.IsScalar())
    return fromYamlScalar(node);
  RawParam v;
  v.text = node.IsSequence() ? "a list" : node.IsMap() ? "a map" : "null";
  return v;
}

// Parameter files are small flat maps: a bound on size and nesting keeps any parser on safe ground.
std::string guardText(const std::string& text)
{
  if (text.size() > (1u << 20))
    return "is larger than 1 MB";
  int depth = 0;
  for (char c : text)
  {
    depth += (c == '[' || c == '{') ? 1 : (c == ']' || c == '}') ? -1 : 0;
    if (depth > 64)
      return "is nested more than 64 levels deep";
  }
  return {};
}

std::string readText(const std::string& path, std::string* text)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return "cannot open parameter file '" + path + "'";
  std::stringstream buffer;
  buffer << in.rdbuf();
  *text = buffer.str();
  if (text->compare(0, 3, "\xEF\xBB\xBF") == 0)  // UTF-8 byte order mark
    text->erase(0, 3);
  const std::string guard = guardText(*text);
  return guard.empty() ? std::string() : "'" + path + "' " + guard;
}

std::string joined(const std::string& path, const std::vector<std::string>& errors)
{
  std::string out = "'" + path + "': ";
  for (size_t i = 0; i < errors.size(); ++i)
    out += (i ? "; " : "") + errors[i];
  return out;
}

// Every entry of the map `root` into `config`; the reasons for the bad ones in `errors`.
template <typename Config>
void readEntries(const YAML::Node& root, Config* config, std::vector<std::string>* errors)
{
  std::map<std::string, int> line_of;
  for (const auto& entry : root)
  {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string("<not a name>");
    const int line = entry.first.Mark().line + 1;
    if (!line_of.emplace(key, line).second)
    {
      errors->push_back("duplicate key '" + key + "' (lines " + std::to_string(line_of[key]) + " and " +
                        std::to_string(line) + ")");
      continue;
    }
    if (rosLayerKeys().count(key) != 0)
      continue;
    const std::string error = setCheckedIn(key, fromYaml(entry.second), config);
    if (!error.empty())
      errors->push_back(error);
  }
}

template <typename Config>
std::string loadYaml(const std::string& path, Config* config)
{
  std::string text;
  const std::string read_error = readText(path, &text);
  if (!read_error.empty())
    return read_error;
  YAML::Node root;
  try
  {
    root = YAML::Load(text);
  }
  catch (const YAML::Exception& e)
  {
    return "cannot parse '" + path + "' as YAML: " + e.what();
  }
  if (root.IsNull())
    return {};  // an empty file sets nothing
  if (!root.IsMap())
    return "'" + path + "' is not a YAML map of parameter: value";
  Config candidate = *config;
  std::vector<std::string> errors;
  readEntries(root, &candidate, &errors);
  std::vector<std::string> involved;
  const std::string cross = ruleError(candidate, &involved);
  if (!cross.empty())
    errors.push_back(cross);
  if (!errors.empty())
    return joined(path, errors);
  *config = candidate;
  return {};
}

// ---- the parameter server --------------------------------------------------------------------------

RawParam fromXmlRpc(XmlRpc::XmlRpcValue& value)
{
  RawParam v;
  switch (value.getType())
  {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      v.kind = RawParam::Kind::Bool;
      v.boolean = static_cast<bool>(value);
      v.text = v.boolean ? "true" : "false";
      break;
    case XmlRpc::XmlRpcValue::TypeInt:
      v.kind = RawParam::Kind::Int;
      v.integer = static_cast<int>(value);
      v.text = std::to_string(v.integer);
      break;
    case XmlRpc::XmlRpcValue::TypeDouble:
      v.kind = RawParam::Kind::Double;
      v.real = static_cast<double>(value);
      v.text = fmt(v.real);
      break;
    case XmlRpc::XmlRpcValue::TypeString:
      v.kind = RawParam::Kind::String;
      v.text = static_cast<std::string>(value);
      break;
    default:
      v.text = value.getType() == XmlRpc::XmlRpcValue::TypeArray ? "a list" : "a value of another type";
  }
  return v;
}

// The direct children of nh's namespace (not the parameters of sub-namespaces).
std::vector<std::string> privateKeys(const ros::NodeHandle& nh)
{
  std::vector<std::string> names, keys;
  ros::param::getParamNames(names);
  const std::string prefix = nh.getNamespace() == "/" ? "/" : nh.getNamespace() + "/";
  for (const std::string& name : names)
    if (name.compare(0, prefix.size(), prefix) == 0 && name.find('/', prefix.size()) == std::string::npos)
      keys.push_back(name.substr(prefix.size()));
  return keys;
}

template <typename Config>
std::string describeDefault(const std::string& key, const Config& config)
{
  const auto desc = findDescription<Config>(key);
  if (!desc)
    return {};
  boost::any value;
  desc->getValue(config, value);
  if (desc->type == "double")
    return fmt(boost::any_cast<double>(value));
  if (desc->type == "int")
    return std::to_string(boost::any_cast<int>(value));
  return boost::any_cast<bool>(value) ? "true" : "false";
}

template <typename Config>
std::vector<std::string> readServer(const ros::NodeHandle& nh, Config* config)
{
  std::vector<std::string> errors;
  const Config before = *config;
  for (const std::string& key : privateKeys(nh))
  {
    if (rosLayerKeys().count(key) != 0)
      continue;
    XmlRpc::XmlRpcValue value;
    if (!nh.getParam(key, value))
      continue;
    const std::string error = setCheckedIn(key, fromXmlRpc(value), config);
    if (error.empty())
      continue;
    if (findDescription<Config>(key))
      errors.push_back("parameter ~" + error + ": rejected, keeping " + key + " = " + describeDefault(key, *config));
    else
      errors.push_back("unknown parameter ~" + key + " (ignored)");
  }
  std::vector<std::string> involved;
  const std::string cross = ruleError(*config, &involved);
  if (!cross.empty())
  {
    restore(involved, before, config);
    errors.push_back("parameters: " + cross + ": rejected, keeping the previous values");
  }
  config->__toServer__(nh);  // rosparam get now tells what runs
  return errors;
}

// ---- dynamic_reconfigure ---------------------------------------------------------------------------

template <typename Config>
RawParam fromConfig(const typename Config::AbstractParamDescriptionConstPtr& desc, const Config& config)
{
  boost::any value;
  desc->getValue(config, value);
  XmlRpc::XmlRpcValue x;
  if (desc->type == "double")
    x = boost::any_cast<double>(value);
  else if (desc->type == "int")
    x = boost::any_cast<int>(value);
  else if (desc->type == "bool")
    x = boost::any_cast<bool>(value);
  else
    x = boost::any_cast<std::string>(value);
  return fromXmlRpc(x);
}

template <typename Config>
std::vector<std::string> acceptIn(const Config& current, Config* requested)
{
  std::vector<std::string> errors;
  for (const auto& desc : Config::__getParamDescriptions__())
  {
    Config probe = *requested;
    const std::string error = setCheckedIn(desc->name, fromConfig(desc, *requested), &probe);
    if (error.empty())
      continue;
    restore({desc->name}, current, requested);
    errors.push_back(error + ": rejected, keeping " + desc->name + " = " + describeDefault(desc->name, current));
  }
  std::vector<std::string> involved;
  const std::string cross = ruleError(*requested, &involved);
  if (!cross.empty())
  {
    restore(involved, current, requested);
    errors.push_back(cross + ": rejected, keeping the previous values");
  }
  return errors;
}
}  // namespace

std::string setChecked(const std::string& key, const RawParam& value, TorsoTrackerConfig* config)
{
  return setCheckedIn(key, value, config);
}

std::string setChecked(const std::string& key, const RawParam& value, SilhouetteConfig* config)
{
  return setCheckedIn(key, value, config);
}

std::string loadConfigFile(const std::string& path, TorsoTrackerConfig* config)
{
  return loadYaml(path, config);
}

std::string loadSilhouetteConfigFile(const std::string& path, SilhouetteConfig* config)
{
  return loadYaml(path, config);
}

std::vector<std::string> readParamServer(const ros::NodeHandle& nh, TorsoTrackerConfig* config)
{
  return readServer(nh, config);
}

std::vector<std::string> readParamServer(const ros::NodeHandle& nh, SilhouetteConfig* config)
{
  return readServer(nh, config);
}

std::vector<std::string> acceptChanges(const TorsoTrackerConfig& current, TorsoTrackerConfig* requested)
{
  return acceptIn(current, requested);
}

std::vector<std::string> acceptChanges(const SilhouetteConfig& current, SilhouetteConfig* requested)
{
  return acceptIn(current, requested);
}

BackgroundSubtractionParams toBackgroundParams(const SilhouetteConfig& config)
{
  BackgroundSubtractionParams params;
#define TT_SILHOUETTE_TO_CORE(name, type, level, def, lo, hi, field) assign(config.name, &params.field);
  TORSO_TRACKER_SILHOUETTE_PARAMS(TT_SILHOUETTE_TO_CORE)
#undef TT_SILHOUETTE_TO_CORE
  // The slider is continuous; anything below 0 means "automatic" (-1 for the core).
  if (params.learning_rate < 0.0)
    params.learning_rate = -1.0;
  return params;
}

// ---- the depth front end's table (cfg/DepthSilhouette.cfg) ------------------------------------------

std::string setChecked(const std::string& key, const RawParam& value, DepthSilhouetteConfig* config)
{
  return setCheckedIn(key, value, config);
}

std::vector<std::string> readParamServer(const ros::NodeHandle& nh, DepthSilhouetteConfig* config)
{
  return readServer(nh, config);
}

std::vector<std::string> acceptChanges(const DepthSilhouetteConfig& current, DepthSilhouetteConfig* requested)
{
  return acceptIn(current, requested);
}

DepthSilhouetteParams toDepthSilhouetteParams(const DepthSilhouetteConfig& config)
{
  DepthSilhouetteParams params;
#define TT_DEPTH_TO_CORE(name, type, level, def, lo, hi, field) assign(config.name, &params.field);
  TORSO_TRACKER_DEPTH_PARAMS(TT_DEPTH_TO_CORE)
#undef TT_DEPTH_TO_CORE
  return params;
}

// ---- the torso in 3-D's table (cfg/TorsoPosition.cfg) ---------------------------------------------

std::vector<std::string> readParamServer(const ros::NodeHandle& nh, TorsoPositionConfig* config)
{
  return readServer(nh, config);
}

std::string loadPositionConfigFile(const std::string& path, TorsoPositionConfig* config)
{
  return loadYaml(path, config);
}

TorsoPositionParams toTorsoPositionParams(const TorsoPositionConfig& config)
{
  TorsoPositionParams params;
#define TT_POSITION_TO_CORE(name, type, level, def, lo, hi, field) assign(config.name, &params.field);
  TORSO_TRACKER_POSITION_PARAMS(TT_POSITION_TO_CORE)
#undef TT_POSITION_TO_CORE
  return params;
}

}  // namespace torso_tracker
