#include <torso_tracker/ros/parameters.hpp>

#include <dynamic_reconfigure/Config.h>

#include <opencv2/core/persistence.hpp>

#include <boost/any.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace torso_tracker
{

PipelineParams toPipelineParams(const TorsoTrackerConfig& config)
{
  PipelineParams params;
  PreprocessParams& pre = params.preprocess;
  pre.mode = config.preprocess_mode == 1 ? PreprocessMode::ThesisDoG : PreprocessMode::Contour;
  pre.sigma = config.sigma;
  pre.morph_size = config.morph_size;
  pre.threshold = config.threshold;
  pre.dog_delta = config.dog_delta;
  pre.min_figure_area = config.min_figure_area;

  params.sampling.spacing = config.sample_spacing;
  params.sampling.reference_height = config.sample_reference_height;
  params.sampling.smoothing_sigma = config.contour_smoothing;

  SegmentationParams& seg = params.segmentation;
  seg.num_segments = config.num_segments;
  seg.merge_rule = static_cast<MergeRule>(std::clamp(config.merge_rule, 0, 2));
  seg.merge_ratio = config.merge_ratio;
  seg.persistence_ratio = config.persistence_ratio;
  seg.min_area_fraction = config.min_area_fraction;
  seg.narrowing.neck_ratio = config.neck_ratio;
  seg.narrowing.limb_width = config.limb_width;
  seg.narrowing.elongation = config.limb_elongation;
  seg.narrowing.min_part_fraction = config.min_part_fraction;
  seg.narrowing.hip_height = config.hip_height;

  TrackerParams& tr = params.tracker;
  tr.window_size = config.window_size;
  tr.tolerance = config.tolerance;
  tr.use_matching = config.use_matching;
  tr.hausdorff_fraction = config.hausdorff_fraction;
  tr.search_radius = config.search_radius;
  tr.accept_distance = config.accept_distance;
  tr.max_match_distance = config.max_match_distance;
  tr.drift_correction = config.drift_correction;
  tr.regression = config.regression;
  tr.max_missed_frames = config.max_missed_frames;
  tr.method = config.tracker_method == 0 ? TrackerMethod::Thesis : TrackerMethod::Improved;
  tr.box_model = config.box_model == 0 ? BoxModel::Bounding : BoxModel::Equivalent;
  tr.torso_top = config.torso_top;
  tr.torso_bottom = config.torso_bottom;
  tr.torso_half_width = config.torso_half_width;
  tr.head_band = config.head_band;
  tr.run_weight = config.run_weight;
  tr.run_quantile = config.run_quantile;
  params.label_parts = config.label_parts;
  params.labelling.window_size = config.part_window;
  params.labelling.tolerance = config.part_tolerance;

  FigureTrackingParams& fig = params.figures;
  fig.max_figures = config.max_figures;
  fig.min_figure_fraction = config.min_figure_fraction;
  fig.min_image_fraction = config.min_image_fraction;
  fig.max_bridge = config.max_bridge;
  fig.gate_distance = config.gate_distance;
  fig.gate_area_ratio = config.gate_area_ratio;
  fig.merge_area_ratio = config.merge_area_ratio;
  fig.hold_frames = config.hold_frames;
  fig.confirm_frames = config.confirm_frames;
  return params;
}

void toConfig(const PipelineParams& params, TorsoTrackerConfig* config)
{
  const PreprocessParams& pre = params.preprocess;
  config->preprocess_mode = pre.mode == PreprocessMode::ThesisDoG ? 1 : 0;
  config->sigma = pre.sigma;
  config->morph_size = pre.morph_size;
  config->threshold = pre.threshold;
  config->dog_delta = pre.dog_delta;
  config->min_figure_area = pre.min_figure_area;

  config->sample_spacing = params.sampling.spacing;
  config->sample_reference_height = params.sampling.reference_height;
  config->contour_smoothing = params.sampling.smoothing_sigma;

  const SegmentationParams& seg = params.segmentation;
  config->num_segments = seg.num_segments;
  config->merge_rule = static_cast<int>(seg.merge_rule);
  config->merge_ratio = seg.merge_ratio;
  config->persistence_ratio = seg.persistence_ratio;
  config->min_area_fraction = seg.min_area_fraction;
  config->neck_ratio = seg.narrowing.neck_ratio;
  config->limb_width = seg.narrowing.limb_width;
  config->limb_elongation = seg.narrowing.elongation;
  config->min_part_fraction = seg.narrowing.min_part_fraction;
  config->hip_height = seg.narrowing.hip_height;

  const TrackerParams& tr = params.tracker;
  config->window_size = tr.window_size;
  config->tolerance = tr.tolerance;
  config->use_matching = tr.use_matching;
  config->hausdorff_fraction = tr.hausdorff_fraction;
  config->search_radius = tr.search_radius;
  config->accept_distance = tr.accept_distance;
  config->max_match_distance = tr.max_match_distance;
  config->drift_correction = tr.drift_correction;
  config->regression = tr.regression;
  config->max_missed_frames = tr.max_missed_frames;
  config->tracker_method = tr.method == TrackerMethod::Thesis ? 0 : 1;
  config->box_model = tr.box_model == BoxModel::Bounding ? 0 : 1;
  config->torso_top = tr.torso_top;
  config->torso_bottom = tr.torso_bottom;
  config->torso_half_width = tr.torso_half_width;
  config->head_band = tr.head_band;
  config->run_weight = tr.run_weight;
  config->run_quantile = tr.run_quantile;
  config->label_parts = params.label_parts;
  config->part_window = params.labelling.window_size;
  config->part_tolerance = params.labelling.tolerance;

  const FigureTrackingParams& fig = params.figures;
  config->max_figures = fig.max_figures;
  config->min_figure_fraction = fig.min_figure_fraction;
  config->min_image_fraction = fig.min_image_fraction;
  config->max_bridge = fig.max_bridge;
  config->gate_distance = fig.gate_distance;
  config->gate_area_ratio = fig.gate_area_ratio;
  config->merge_area_ratio = fig.merge_area_ratio;
  config->hold_frames = fig.hold_frames;
  config->confirm_frames = fig.confirm_frames;
}

TorsoTrackerConfig defaultConfig()
{
  return TorsoTrackerConfig::__getDefault__();
}

namespace
{
// Keys of config/default.yaml that only the nodelet reads.
const std::set<std::string> kRosLayerKeys = {"queue_size", "lazy"};

template <typename T, typename Desc, typename Config>
T describedValue(const Desc& desc, const Config& config)
{
  boost::any value;
  desc->getValue(config, value);
  return boost::any_cast<T>(value);
}

// One key of a parameter file: checked against the cfg's type and range, then added to `update`.
// A number of the file: within the cfg's range (and finite), appended to `out`; else the error naming it.
template <typename T, typename Param, typename Desc, typename Config>
std::string rangedEntry(const std::string& path, const std::string& key, const cv::FileNode& node, const Desc& desc,
                        const Config& min, const Config& max, std::vector<Param>* out)
{
  const T v = static_cast<T>(node);
  const T lo = describedValue<T>(desc, min), hi = describedValue<T>(desc, max);
  if (!std::isfinite(static_cast<double>(v)) || v < lo || v > hi)
  {
    std::ostringstream range;
    range << "'" << path << "': " << key << " = " << v << " is outside [" << lo << ", " << hi << "]";
    return range.str();
  }
  Param p;
  p.name = key;
  p.value = v;
  out->push_back(p);
  return {};
}

template <typename Config, typename Desc>
std::string parseEntry(const std::string& path, const std::string& key, const cv::FileNode& node, const Desc& desc,
                       const Config& min, const Config& max, dynamic_reconfigure::Config* update_out)
{
  dynamic_reconfigure::Config& update = *update_out;
  if (desc->type == "double")
  {
    if (!node.isReal() && !node.isInt())
      return "'" + path + "': " + key + " must be a number";
    return rangedEntry<double, dynamic_reconfigure::DoubleParameter>(path, key, node, desc, min, max, &update.doubles);
  }
  else if (desc->type == "int")
  {
    if (!node.isInt())
      return "'" + path + "': " + key + " must be an integer";
    return rangedEntry<int, dynamic_reconfigure::IntParameter>(path, key, node, desc, min, max, &update.ints);
  }
  else if (desc->type == "bool")
  {
    // OpenCV reads YAML booleans as strings.
    const std::string s = node.isString() ? static_cast<std::string>(node) : std::string();
    dynamic_reconfigure::BoolParameter p;
    p.name = key;
    if (s == "true" || s == "True" || s == "TRUE")
      p.value = true;
    else if (s == "false" || s == "False" || s == "FALSE")
      p.value = false;
    else
      return "'" + path + "': " + key + " must be true or false";
    update.bools.push_back(p);
  }
  else
  {
    return "'" + path + "': parameter '" + key + "' has unsupported type " + desc->type;
  }
  return std::string();
}

// Reads a YAML map into a dynamic_reconfigure config of either nodelet (TorsoTrackerConfig, SilhouetteConfig).
template <typename Config>
std::string loadYaml(const std::string& path, Config* config, const std::set<std::string>& skip)
{
  std::ifstream in(path);
  if (!in)
    return "cannot open parameter file '" + path + "'";
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  // OpenCV's YAML reader insists on its directive line; ROS YAML files do not have one.
  if (text.compare(0, 5, "%YAML") != 0)
    text = "%YAML:1.0\n" + text;

  dynamic_reconfigure::Config update;
  try
  {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened())
      return "cannot parse '" + path + "' as YAML";
    const cv::FileNode root = fs.root();
    if (!root.isMap())
      return "'" + path + "' is not a YAML map of parameter: value";
    const Config min = Config::__getMin__();
    const Config max = Config::__getMax__();
    const auto& descriptions = Config::__getParamDescriptions__();
    for (const std::string& key : root.keys())
    {
      if (skip.count(key) != 0)
        continue;
      const cv::FileNode node = root[key];
      auto it = std::find_if(descriptions.begin(), descriptions.end(),
                             [&key](const typename Config::AbstractParamDescriptionConstPtr& d) {
                               return d->name == key;
                             });
      if (it == descriptions.end())
        return "'" + path + "': unknown parameter '" + key + "'";
      const std::string error = parseEntry(path, key, node, *it, min, max, &update);
      if (!error.empty())
        return error;
    }
  }
  catch (const cv::Exception& e)
  {
    return "cannot parse '" + path + "': " + e.what();
  }
  config->__fromMessage__(update);
  return std::string();
}
}  // namespace

std::string loadConfigFile(const std::string& path, TorsoTrackerConfig* config)
{
  return loadYaml(path, config, kRosLayerKeys);
}

BackgroundSubtractionParams toBackgroundParams(const SilhouetteConfig& c)
{
  BackgroundSubtractionParams p;
  p.method = c.method == 1 ? BackgroundMethod::KNN : BackgroundMethod::MOG2;
  p.history = c.history;
  p.var_threshold = c.var_threshold;
  p.dist2_threshold = c.dist2_threshold;
  p.remove_shadows = c.remove_shadows;
  p.shadow_threshold = c.shadow_threshold;
  // The slider is continuous; anything below 0 means "automatic".
  p.learning_rate = c.learning_rate < 0.0 ? -1.0 : c.learning_rate;
  p.open_size = c.open_size;
  p.close_size = c.close_size;
  p.init_frames = c.init_frames;
  p.init_stride = c.init_stride;
  p.model_width = c.model_width;
  p.hold_still_frames = c.hold_still_frames;
  return p;
}

std::string loadSilhouetteConfigFile(const std::string& path, SilhouetteConfig* config)
{
  return loadYaml(path, config, kRosLayerKeys);
}

}  // namespace torso_tracker
