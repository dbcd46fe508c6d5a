// The pipeline facade: cv::Mat silhouette in, segments and tracked torso out. ROS-free.
#pragma once

#include <torso_tracker/body_labelling.hpp>
#include <torso_tracker/confidence.hpp>
#include <torso_tracker/contour_sampling.hpp>
#include <torso_tracker/figure_tracking.hpp>
#include <torso_tracker/flow_segmentation.hpp>
#include <torso_tracker/preprocessing.hpp>
#include <torso_tracker/torso_tracking.hpp>
#include <torso_tracker/types.hpp>

#include <string>

namespace torso_tracker
{

struct PipelineParams
{
  PreprocessParams preprocess;
  SamplingParams sampling;
  SegmentationParams segmentation;
  TrackerParams tracker;
  LabellingParams labelling;
  FigureTrackingParams figures;     ///< several people (thesis 6.3.1)
  bool label_parts = true;          ///< label head, arms and legs (thesis 6.1); false: only "torso"
  bool carve_torso = true;          ///< with the Improved method: cut the torso segment along its box (torso_carving.hpp)
  ConfidenceModel confidence_model = defaultConfidenceModel();  ///< confidence = its probability (not with Thesis)
  int max_image_side = 8192;        ///< larger images are refused (documented size limit) [px]
  long max_image_pixels = 25000000; ///< larger images are refused [px]
};

/// Empty when the parameters are usable; otherwise what is wrong with them: each parameter of
/// cfg/TorsoTracker.cfg outside its range there (or not finite), the rules between parameters, core-only fields.
std::string validateParams(const PipelineParams& params);

/// The rules between parameters (torso_top < torso_bottom): empty when they hold, else the reason, and the
/// cfg names of the parameters involved in `involved` (if given).
std::string crossFieldError(const PipelineParams& params, std::vector<std::string>* involved);

struct FrameResult
{
  bool ok = false;               ///< false: the frame was refused (error says why); nothing else is set
  std::string error;
  PreprocessResult preprocess;   ///< of the largest figure
  Segmentation segmentation;     ///< the primary figure's (empty when there is none)
  TorsoEstimate torso;           ///< the primary figure's (invalid when there is none)
  std::vector<FigureResult> figures;  ///< every live track, lowest id first (thesis 6.3.1)
  int primary = -1;              ///< index into figures of the primary figure, -1 when no track was seen
  std::vector<Segmentation> merged;   ///< blobs of several overlapping people (their tracks are occluded)
  std::vector<ConfidenceFeatures> confidence_features;  ///< per entry of figures (confidence.hpp)
};

class Pipeline
{
public:
  explicit Pipeline(const PipelineParams& params = PipelineParams());

  /// Applies new parameters (validated first; returns the error and keeps the old ones if invalid).
  /// A change of a parameter of level RESET in cfg/TorsoTracker.cfg resets the tracker (its back window
  /// would mix two settings); other changes apply from the next frame.
  std::string setParams(const PipelineParams& params);
  const PipelineParams& params() const { return params_; }

  /// One frame: a CV_8UC1 silhouette (non-zero = figure) taken at `stamp` seconds.
  /// `colour`: the camera image the silhouette was made from (CV_8UC3 BGR of the silhouette's size), whose
  /// colours of each figure help keep the identities of people who cross (figure_tracking.hpp); empty (or of
  /// another type or size): position and size only. Never throws: bad input gives ok = false and an error.
  FrameResult process(const cv::Mat& silhouette, double stamp, const cv::Mat& colour = cv::Mat());

  /// Segmentation of the largest figure only (no tracking state touched).
  Segmentation segment(const cv::Mat& silhouette, PreprocessResult* preprocessed = nullptr) const;

  void reset();

private:
  Segmentation segmentFigure(const PreprocessResult& pre) const;
  void carve(FigureResult& figure) const;

  PipelineParams params_;
  FigureTracker figure_tracker_;
  ConfidenceEstimator confidence_;
};

}  // namespace torso_tracker
