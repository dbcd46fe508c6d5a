#include <torso_tracker/pipeline.hpp>

#include <torso_tracker/curve_reconstruction.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <exception>
#include <map>
#include <sstream>

namespace torso_tracker
{
namespace
{
bool segmentationChanged(const PipelineParams& a, const PipelineParams& b)
{
  const auto& pa = a.preprocess;
  const auto& pb = b.preprocess;
  const auto& sa = a.segmentation;
  const auto& sb = b.segmentation;
  return pa.mode != pb.mode || pa.sigma != pb.sigma || pa.morph_size != pb.morph_size ||
         pa.threshold != pb.threshold || pa.dog_delta != pb.dog_delta || pa.min_figure_area != pb.min_figure_area ||
         a.sampling.spacing != b.sampling.spacing || a.sampling.reference_height != b.sampling.reference_height ||
         a.sampling.smoothing_sigma != b.sampling.smoothing_sigma ||
         sa.num_segments != sb.num_segments || sa.merge_rule != sb.merge_rule || sa.merge_ratio != sb.merge_ratio ||
         sa.persistence_ratio != sb.persistence_ratio || sa.min_area_fraction != sb.min_area_fraction ||
         sa.narrowing.neck_ratio != sb.narrowing.neck_ratio || sa.narrowing.limb_width != sb.narrowing.limb_width ||
         sa.narrowing.elongation != sb.narrowing.elongation ||
         sa.narrowing.min_part_fraction != sb.narrowing.min_part_fraction ||
         sa.narrowing.max_part_fraction != sb.narrowing.max_part_fraction ||
         sa.narrowing.hip_height != sb.narrowing.hip_height ||
         a.figures.max_figures != b.figures.max_figures ||
         a.figures.min_figure_fraction != b.figures.min_figure_fraction || a.figures.max_bridge != b.figures.max_bridge ||
         a.figures.min_image_fraction != b.figures.min_image_fraction;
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

std::string validateParams(const PipelineParams& p)
{
  std::ostringstream err;
  const auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (bad(p.preprocess.sigma, 0.0, 50.0))
    err << "sigma must be in [0, 50]; ";
  if (p.preprocess.morph_size < 0 || p.preprocess.morph_size > 255)
    err << "morph_size must be in [0, 255]; ";
  if (p.preprocess.threshold < 0 || p.preprocess.threshold > 254)
    err << "threshold must be in [0, 254]; ";
  if (bad(p.preprocess.dog_delta, 0.01, 20.0))
    err << "dog_delta must be in [0.01, 20]; ";
  if (bad(p.preprocess.min_figure_area, 0.0, 1e12))
    err << "min_figure_area must be >= 0; ";
  if (bad(p.sampling.spacing, 0.5, 1000.0))
    err << "sample_spacing must be in [0.5, 1000]; ";
  if (bad(p.sampling.reference_height, 0.0, 100000.0))
    err << "sample_reference_height must be in [0, 100000]; ";
  if (bad(p.sampling.smoothing_sigma, 0.0, 100.0))
    err << "contour_smoothing must be in [0, 100]; ";
  if (p.sampling.max_samples < 3)
    err << "max_samples must be >= 3; ";
  if (p.segmentation.num_segments < 1 || p.segmentation.num_segments > 1000)
    err << "num_segments must be in [1, 1000]; ";
  if (bad(p.segmentation.merge_ratio, 0.0, 100.0) || bad(p.segmentation.persistence_ratio, 0.0, 100.0))
    err << "merge ratios must be in [0, 100]; ";
  if (bad(p.segmentation.min_area_fraction, 0.0, 1.0))
    err << "min_area_fraction must be in [0, 1]; ";
  const NarrowingParams& nw = p.segmentation.narrowing;
  if (bad(nw.neck_ratio, 0.05, 1.0) || bad(nw.limb_width, 0.1, 2.0) || bad(nw.elongation, 0.0, 10.0) ||
      bad(nw.max_part_fraction, 0.0, 0.5) || bad(nw.min_part_fraction, 0.0, nw.max_part_fraction) ||
      bad(nw.hip_height, 0.0, 0.9) || bad(nw.hip_reach, 0.0, 1.0) || bad(nw.behind, 0.1, 10.0))
    err << "neck_ratio must be in [0.05, 1], limb_width in [0.1, 2], limb_elongation in [0, 10], "
           "min_part_fraction in [0, max_part_fraction (0.3)], hip_height in [0, 0.9]; ";
  if (p.tracker.window_size < 1 || p.tracker.window_size > 10000)
    err << "window_size must be in [1, 10000]; ";
  if (bad(p.tracker.tolerance, 0.0, 1000.0))
    err << "tolerance must be in [0, 1000]; ";
  if (bad(p.tracker.hausdorff_fraction, 1e-3, 1.0))
    err << "hausdorff_fraction must be in (0, 1]; ";
  if (p.tracker.search_radius < 0 || p.tracker.search_radius > 1000)
    err << "search_radius must be in [0, 1000]; ";
  if (bad(p.tracker.accept_distance, 0.0, 1e6) || bad(p.tracker.max_match_distance, 0.0, 1e6))
    err << "match distances must be >= 0; ";
  if (p.labelling.window_size < 1 || p.labelling.window_size > 10000 || bad(p.labelling.tolerance, 0.0, 1000.0))
    err << "labelling window_size must be in [1, 10000] and tolerance in [0, 1000]; ";
  const FigureTrackingParams& f = p.figures;
  if (f.max_figures < 1 || f.max_figures > 64)
    err << "max_figures must be in [1, 64]; ";
  if (bad(f.min_figure_fraction, 0.0, 1.0))
    err << "min_figure_fraction must be in [0, 1]; ";
  if (bad(f.min_image_fraction, 0.0, 1.0))
    err << "min_image_fraction must be in [0, 1]; ";
  if (bad(f.max_bridge, 0.0, 1.0))
    err << "max_bridge must be in [0, 1]; ";
  if (bad(f.gate_distance, 0.0, 100.0) || bad(f.gate_area_ratio, 1.0, 1000.0) || bad(f.merge_area_ratio, 1.0, 1000.0))
    err << "gate_distance must be in [0, 100], gate_area_ratio and merge_area_ratio in [1, 1000]; ";
  if (f.hold_frames < 0 || f.hold_frames > 100000 || f.confirm_frames < 1 || f.confirm_frames > 1000)
    err << "hold_frames must be in [0, 100000] and confirm_frames in [1, 1000]; ";
  if (bad(f.held_confidence_decay, 0.0, 1.0))
    err << "held_confidence_decay must be in [0, 1]; ";
  if (p.tracker.max_missed_frames < 0)
    err << "max_missed_frames must be >= 0; ";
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
  const bool reset_needed = segmentationChanged(params_, params);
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

FrameResult Pipeline::process(const cv::Mat& silhouette, double stamp)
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
    if (!pre.empty())
      r.preprocess = std::move(pre.front());
    FigureFrame frame = figure_tracker_.update(std::move(segmentations), stamp);
    if (frame.reset)
      confidence_.reset();
    r.figures = std::move(frame.figures);
    // Issue 14: confidence = the calibrated probability that the box is right (the thesis's stays in
    // area_confidence, and is what the Thesis method publishes).
    confidence_.apply(r.figures, silhouette.size(), params_.confidence_model,
                      params_.tracker.method != TrackerMethod::Thesis, params_.tracker, fp.confirm_frames,
                      &r.confidence_features);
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
