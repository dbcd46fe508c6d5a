// A confidence a robot can act on (issue 14): the calibrated probability that a figure's reported torso box
// has IoU >= 0.5 with the true torso. Features from what the tracker knows per figure and frame (the thesis's
// area confidence and its source, the partial-Hausdorff match, the segment structure, temporal stability, the
// figure's size, shape and border contact, the track's age), mapped by a frozen logistic model
// (config/confidence_model.yaml, refitted by scripts/fit_confidence). ROS-free.
#pragma once

#include <torso_tracker/figure_tracking.hpp>
#include <torso_tracker/torso_tracking.hpp>

#include <opencv2/core.hpp>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace torso_tracker
{

/// Number of features; their order is confidenceFeatureNames().
constexpr int kNumConfidenceFeatures = 33;

using ConfidenceFeatures = std::array<double, kNumConfidenceFeatures>;

/// The features' names, in order (the model file names them; a mismatch is refused when it is loaded).
const std::vector<std::string>& confidenceFeatureNames();

/// Intersection over union of two boxes (0 when either is empty).
double boxIoU(const cv::Rect2f& a, const cv::Rect2f& b);

/// The features of one figure this frame. `figure.torso.area_confidence` must hold the thesis's confidence
/// (what the tracker computed), `image` is the silhouette's size, `previous` this track's box of the previous
/// frame (nullptr: none), `tracker` the tracker's parameters (match-distance scale), `confirm_frames` the
/// tracks' confirmation count (age scale).
ConfidenceFeatures confidenceFeatures(const FigureResult& figure, const cv::Size& image, const cv::Rect2f* previous,
                                      const TrackerParams& tracker, int confirm_frames);

/// p = sigmoid(bias + sum_i weights[i] * (x[i] - mean[i]) / scale[i]).
struct ConfidenceModel
{
  std::vector<std::string> names;  ///< feature names, as confidenceFeatureNames()
  std::vector<double> mean, scale, weights;
  double bias = 0.0;
  std::string description;         ///< how it was fitted (free text from the file)
  bool empty() const { return weights.empty(); }
  double probability(const ConfidenceFeatures& x) const;
};

/// Reads a model written by scripts/fit_confidence (OpenCV FileStorage YAML: names, mean, scale, weights, bias,
/// description). Returns an empty string, or what is wrong (unreadable file, missing key, wrong feature names
/// or lengths, non-finite values, scale <= 0); on error *model is left unchanged.
std::string loadConfidenceModel(const std::string& path, ConfidenceModel* model);
/// The same from the file's text.
std::string parseConfidenceModel(const std::string& text, ConfidenceModel* model);

/// The model frozen in the repository (config/confidence_model.yaml, compiled in at build time). Empty when that
/// file does not fit this build's features (defaultConfidenceModelError() says why; the confidence is then the
/// thesis's until the model is refitted with scripts/fit_confidence and the package rebuilt).
const ConfidenceModel& defaultConfidenceModel();
const std::string& defaultConfidenceModelError();

/// Per track, the previous frame's box, so that temporal stability can be computed; applies a model to every
/// figure of a frame.
class ConfidenceEstimator
{
public:
  /// For every figure: area_confidence = the tracker's confidence (the thesis's), features computed, and with
  /// `calibrated` its torso.confidence = the model's probability (a held or occluded track: at most the
  /// tracker's value, so a decayed hold never rises). Figures without a valid torso get 0. `features` gets one
  /// entry per figure.
  void apply(std::vector<FigureResult>& figures, const cv::Size& image, const ConfidenceModel& model,
             bool calibrated, const TrackerParams& tracker, int confirm_frames,
             std::vector<ConfidenceFeatures>* features);
  void reset() { previous_.clear(); }

private:
  std::map<int, cv::Rect2f> previous_;  ///< track id -> last frame's torso box
};

}  // namespace torso_tracker
