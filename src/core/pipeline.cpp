#include <torso_tracker/pipeline.hpp>

#include <torso_tracker/TorsoTrackerParams.h>
#include <torso_tracker/curve_reconstruction.hpp>
#include <torso_tracker/param_number.hpp>
#include <torso_tracker/torso_carving.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <sstream>
#include <type_traits>

namespace torso_tracker
{
namespace
{
std::string fmt(double v)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", v);
  return text;
}

// A table row's range: the numbers of cfg/TorsoTracker.cfg, so every path checks the same ones.
void checkRange(const char* name, double v, double lo, double hi, std::ostringstream& err)
{
  if (!std::isfinite(v) || v < lo || v > hi)
    err << name << " = " << fmt(v) << " is outside [" << fmt(lo) << ", " << fmt(hi) << "]; ";
}

// A change of a row of level RESET makes the back window meaningless.
bool resetNeeded(const PipelineParams& a, const PipelineParams& b)
{
#define TT_RESET_ROW(name, type, level, def, lo, hi, field) \
  if (((level)&TORSO_TRACKER_PARAMS_RESET_LEVEL) != 0 && !(a.field == b.field))  \
    return true;
  TORSO_TRACKER_PARAMS(TT_RESET_ROW)
#undef TT_RESET_ROW
  return false;
}

// Raw edge pixels sit on a grid: ties between 1 px and sqrt(2) px neighbours make NN-crust branch at
// staircase corners. One centroid per cell of the given size gives an irregular, well-spaced sample.
std::vector<cv::Point2f> decimate(const std::vector<cv::Point2f>& pts, double cell)
{
  std::map<std::pair<int, int>, std::pair<cv::Point2f, int>> cells;
  for (const auto& p : pts)
  {
    auto& c = cells[{static_cast<int>(std::floor(p.x / cell)), static_cast<int>(std::floor(p.y / cell))}];
    c.first += p;
    ++c.second;
  }
  std::vector<cv::Point2f> out;
  out.reserve(cells.size());
  for (const auto& [key, c] : cells)
    out.push_back(c.first / static_cast<float>(c.second));
  return out;
}

std::vector<std::vector<cv::Point2f>> boundaryCurves(const PreprocessResult& pre, const PipelineParams& p,
                                                     double spacing)
{
  std::vector<std::vector<cv::Point2f>> curves;
  if (p.preprocess.mode == PreprocessMode::Contour)
  {
    SamplingParams s = p.sampling;
    s.spacing = spacing;
    s.reference_height = 0.0;  // `spacing` is already the figure's
    auto loop = sampleContour(pre.outer_contour, s);
    if (loop.size() >= 3)
      curves.push_back(std::move(loop));
  }
  else
  {
    // Thesis path: the unordered DoG edge pixels are reconstructed into closed curves, then resampled so the
    // triangulation sees the same spacing as on the contour path.
    for (auto& c : reconstructCurves(decimate(pre.edge_points, std::max(2.0, 0.75 * spacing))))
    {
      auto loop = resampleLoop(c, spacing, p.sampling.max_samples);
      if (loop.size() >= 3)
        curves.push_back(std::move(loop));
    }
    std::sort(curves.begin(), curves.end(), [](const auto& a, const auto& b) {
      return std::abs(cv::contourArea(a)) > std::abs(cv::contourArea(b));
    });
  }
  return curves;
}
}  // namespace

std::string crossFieldError(const PipelineParams& p, std::vector<std::string>* involved)
{
  if (p.tracker.torso_top < p.tracker.torso_bottom)
    return {};
  if (involved)
    *involved = {"torso_top", "torso_bottom"};
  return "torso_top = " + fmt(p.tracker.torso_top) + " must be below torso_bottom = " + fmt(p.tracker.torso_bottom);
}

std::string validateParams(const PipelineParams& p)
{
  std::ostringstream err;
#define TT_RANGE_ROW(name, type, level, def, lo, hi, field) checkRange(#name, paramNumber(p.field), lo, hi, err);
  TORSO_TRACKER_PARAMS(TT_RANGE_ROW)
#undef TT_RANGE_ROW
  const std::string cross = crossFieldError(p, nullptr);
  if (!cross.empty())
    err << cross << "; ";
  // Fields of the core that are no parameters of the table.
  const auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (p.sampling.max_samples < 3)
    err << "max_samples must be >= 3; ";
  const NarrowingParams& nw = p.segmentation.narrowing;
  if (bad(nw.max_part_fraction, 0.0, 0.5) || nw.min_part_fraction > nw.max_part_fraction || bad(nw.hip_reach, 0.0, 1.0) ||
      bad(nw.behind, 0.1, 10.0))
    err << "max_part_fraction must be in [min_part_fraction, 0.5], hip_reach in [0, 1], behind in [0.1, 10]; ";
  if (bad(p.figures.held_confidence_decay, 0.0, 1.0))
    err << "held_confidence_decay must be in [0, 1]; ";
  if (p.max_image_side < 1 || p.max_image_pixels < 1)
    err << "image size limits must be positive; ";
  std::string s = err.str();
  if (!s.empty())
    s.resize(s.size() - 2);
  return s;
}

Pipeline::Pipeline(const PipelineParams& params)
  : params_(params), figure_tracker_(params.figures, params.tracker, params.labelling, params.label_parts)
{
}

std::string Pipeline::setParams(const PipelineParams& params)
{
  std::string err = validateParams(params);
  if (!err.empty())
    return err;
  const bool reset_needed = resetNeeded(params_, params);
  params_ = params;
  figure_tracker_.setParams(params.figures, params.tracker, params.labelling, params.label_parts);
  if (reset_needed)
    reset();
  return {};
}

void Pipeline::reset()
{
  figure_tracker_.reset();
  confidence_.reset();
}

Segmentation Pipeline::segment(const cv::Mat& silhouette, PreprocessResult* preprocessed) const
{
  PreprocessResult pre = preprocess(silhouette, params_.preprocess);
  Segmentation seg = segmentFigure(pre);
  if (preprocessed)
    *preprocessed = std::move(pre);
  return seg;
}

Segmentation Pipeline::segmentFigure(const PreprocessResult& pre) const
{
  Segmentation seg;
  if (pre.has_figure())
  {
    // A figure taller than reference_height is sampled as if it were that tall (its shape, not its pixels).
    double spacing = figureSpacing(params_.sampling, pre.figure_box.height);
    const double scale = spacing / params_.sampling.spacing;
    auto curves = boundaryCurves(pre, params_, spacing);
    seg = segmentCurves(curves, params_.segmentation);
    // A boundary edge that is not a Delaunay edge means the sample is too sparse there. The triangulation
    // enforces it as a constraint; with `densify` the whole contour is resampled denser once first.
    if (params_.sampling.densify && seg.missing_delaunay_edges > 0 && spacing > 1.0)
    {
      spacing = std::max(1.0, spacing / 2.0);
      curves = boundaryCurves(pre, params_, spacing);
      seg = segmentCurves(curves, params_.segmentation);
    }
    seg.figure_box = pre.figure_box;
    seg.sample_scale = scale;
  }
  return seg;
}

// After the confidence, which was fitted on the segments as the flow gives them.
void Pipeline::carve(FigureResult& figure) const
{
  TorsoEstimate& t = figure.torso;
  if (!t.valid || t.segment_index < 0)
    return;
  // A leaning body is carved along its box in its own frame, not along that box's bounding box; a bending one
  // along the box of its own height (its thighs are in front of the pelvis the published box reaches down to).
  const LeaningBox lean = leaningTorsoBox(figure.segmentation, params_.tracker);
  const bool leaning = lean.lean != 0.f && lean.box.area() > 0.f;
  const cv::Rect2f own = bodyProportionBox(figure.segmentation, params_.tracker);
  CarvedTorso c = carveTorso(figure.segmentation, t.segment_index, leaning ? lean.box : own.area() > 0.f ? own : t.box,
                             params_.segmentation.min_area_fraction, params_.label_parts, leaning ? lean.lean : 0.f,
                             lean.pivot);
  figure.segmentation = std::move(c.segmentation);
  t.segment_index = c.torso_index;
}

FrameResult Pipeline::process(const cv::Mat& silhouette, double stamp, const cv::Mat& colour)
{
  FrameResult r;
  try
  {
    if (silhouette.empty())
    {
      r.error = "empty image";
      return r;
    }
    if (silhouette.type() != CV_8UC1)
    {
      r.error = "image must be CV_8UC1 (got type " + std::to_string(silhouette.type()) + ")";
      return r;
    }
    if (silhouette.cols > params_.max_image_side || silhouette.rows > params_.max_image_side ||
        static_cast<long>(silhouette.cols) * silhouette.rows > params_.max_image_pixels)
    {
      r.error = "image " + std::to_string(silhouette.cols) + "x" + std::to_string(silhouette.rows) +
                " exceeds the size limit (" + std::to_string(params_.max_image_side) + " px a side, " +
                std::to_string(params_.max_image_pixels) + " px)";
      return r;
    }
    if (!std::isfinite(stamp))
    {
      r.error = "stamp is not finite";
      return r;
    }
    // Thesis 6.3.1: each connected component is segmented alone and continues its own track.
    const FigureTrackingParams& fp = params_.figures;
    std::vector<PreprocessResult> pre =
        preprocessFigures(silhouette, params_.preprocess, fp.max_figures, fp.min_figure_fraction,
                          fp.max_figures > 1 ? figure_tracker_.predictedCentroids(stamp) : std::vector<cv::Point2f>(),
                          fp.max_bridge, fp.min_image_fraction);
    std::vector<Segmentation> segmentations;
    segmentations.reserve(pre.size());
    for (const PreprocessResult& figure : pre)
      segmentations.push_back(segmentFigure(figure));
    std::vector<Appearance> appearances;
    if (fp.appearance_weight > 0.0 && colour.type() == CV_8UC3 && colour.size() == silhouette.size())
      for (const PreprocessResult& figure : pre)
        appearances.push_back(measureAppearance(colour, silhouette, figure.outer_contour));
    if (!pre.empty())
      r.preprocess = std::move(pre.front());
    FigureFrame frame = figure_tracker_.update(std::move(segmentations), stamp, std::move(appearances));
    if (frame.reset)
      confidence_.reset();
    r.figures = std::move(frame.figures);
    // Issue 14: confidence = the calibrated probability that the box is right (the thesis's stays in
    // area_confidence, and is what the Thesis method publishes).
    confidence_.apply(r.figures, silhouette.size(), params_.confidence_model,
                      params_.tracker.method != TrackerMethod::Thesis, params_.tracker, fp.confirm_frames,
                      &r.confidence_features);
    if (params_.carve_torso && params_.tracker.method == TrackerMethod::Improved)
      for (FigureResult& figure : r.figures)
        carve(figure);
    r.primary = frame.primary;
    r.merged = std::move(frame.merged);
    if (r.primary >= 0)
    {
      const FigureResult& primary = r.figures[static_cast<size_t>(r.primary)];
      r.segmentation = primary.segmentation;
      r.torso = primary.torso;
    }
    r.torso.reset = r.torso.reset || frame.reset;
    r.ok = true;
  }
  catch (const std::exception& e)
  {
    // CGAL and OpenCV report precondition failures as exceptions: the frame is refused, the tracker kept.
    r = FrameResult();
    r.error = std::string("internal error: ") + e.what();
  }
  return r;
}

}  // namespace torso_tracker
