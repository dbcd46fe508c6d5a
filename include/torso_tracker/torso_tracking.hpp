// Torso identification over time (thesis 3.5.3, 4.4.3, 4.6.2-4.6.3): back window, area confidence,
// confidence-weighted model update, drift correction, matching and output smoothing.
#pragma once

#include <torso_tracker/matching.hpp>
#include <torso_tracker/types.hpp>

#include <deque>
#include <vector>

namespace torso_tracker
{

enum class BoxModel
{
  Bounding = 0,    ///< the thesis: the bounding box of the torso segment
  Equivalent = 1,  ///< the rectangle with the segment's area centroid and second moments (thin neck and crotch
                   ///< protrusions weigh little)
};

enum class TrackerMethod
{
  Thesis = 0,    ///< the thesis's box: window mean of the largest (or combined) segment's box, matched and drifted
  Improved = 1,  ///< the thesis's tracker for state and confidence; the reported box is the body-proportion box of
                 ///< the current frame (bodyProportionBox), which scores better against ground truth
};

struct TrackerParams
{
  TrackerMethod method = TrackerMethod::Improved;  ///< which box is reported (the thesis variant stays selectable)
  double torso_half_width = 1.05;   ///< Improved: torso half-width cap in maximal-ball radii
  double torso_top = 0.175;         ///< Improved: torso top (neck base) as a fraction of the figure height
  double torso_bottom = 0.48;       ///< Improved: torso bottom (hips) as a fraction of the figure height
  double head_band = 0.5;           ///< Improved: the figure's top is read within +- this many radii of the ball
  double run_weight = 0.7;          ///< Improved: weight of the rows' silhouette runs in the box's sides (0: off)
  double run_quantile = 0.55;       ///< Improved: the sides are this outer quantile of the runs' ends
  double lean_min_angle = 25.0;     ///< Improved: a body leaning more than this [deg] is boxed along its axis (90: never)
  double bend_tolerance = 0.04;     ///< Improved: feet that stay within this share of the standing height while the
                                    ///< figure gets shorter: a bend, boxed against the standing height (0: off)
  BoxModel box_model = BoxModel::Equivalent;  ///< which box of a segment the model tracks
  int window_size = 7;            ///< W_s, frames in the back window (thesis 4.5)
  double tolerance = 1.0;         ///< t, in standard deviations (thesis 4.5)
  bool use_matching = true;       ///< partial-Hausdorff matching of the updated model (3.5.3.2)
  double hausdorff_fraction = 0.8;///< K as a fraction of the model points
  int search_radius = 12;         ///< translation search half-width [px]
  double accept_distance = 1.0;   ///< early acceptance: a match within this ends the search [px]
  double max_match_distance = 4.0;///< a best match worse than this lowers the confidence [px]
  bool drift_correction = true;   ///< shift the box by half its distance to the contour (4.6.3)
  bool regression = true;         ///< smooth the output by linear regression over the window (4.4.3.2)
  int max_missed_frames = 10;     ///< frames without a figure before the tracker resets
};

/// SEM = sigma_a / sqrt(m), equation 3.5 (population standard deviation over the m window areas).
double standardErrorOfMean(const std::vector<double>& areas);

/// Area confidence of one area against the window's areas, equation 3.6.
double areaConfidence(double area, const std::vector<double>& window_areas, double tolerance);

/// Equation 3.6 with sigma_a floored at min_relative_sigma * mu_a (for both the tolerance band and the
/// SEM), so that a window of one frame or of identical areas does not reject every new measurement.
double areaConfidence(double area, const std::vector<double>& window_areas, double tolerance,
                      double min_relative_sigma);

/// The sigma floor the tracker uses: 10 % of the window's mean torso area.
constexpr double kAreaSigmaFloor = 0.1;

/// Confidence-weighted mean box, equation 3.7 (weights normalised to sum to one).
/// Returns an empty rect when all weights are zero.
cv::Rect2f weightedBox(const std::vector<cv::Rect2f>& boxes, const std::vector<double>& weights);

/// The largest and second-largest segments as one (thesis 4.4.3.1, 4.6.2): area sum, union box, union of
/// samples and outlines, area-weighted centroid; the ball of the larger one.
Segment combineSegments(const Segment& a, const Segment& b);

/// Contour vertices inside `box`, edges included.
std::vector<cv::Point2f> verticesInBox(const std::vector<std::vector<cv::Point2f>>& contours, const cv::Rect2f& box);

/// Drift correction (4.6.3): on each side of the box, the gap to the outermost contour vertex inside that
/// half of the box where the contour runs parallel to the side (vertical for left/right, horizontal for
/// top/bottom); the box is shifted in x and y by half the sum of the two gaps on that axis. Contours must
/// be ordered loops (a vertex's direction comes from its neighbours). Unchanged without such vertices.
cv::Rect2f driftCorrection(const cv::Rect2f& box, const std::vector<std::vector<cv::Point2f>>& contours);

/// Least-squares line through each box corner coordinate against time, evaluated at `at` (4.4.3.2).
/// Fewer than two distinct stamps: the mean box.
cv::Rect2f regressBox(const std::vector<double>& stamps, const std::vector<cv::Rect2f>& boxes, double at);

/// Body-proportion box of the torso (TrackerMethod::Improved). The torso segment is the one with the largest
/// maximal ball (the thickest part of a body is its torso, whatever the segments' areas). Horizontally: centred
/// on that segment's equivalent rectangle, as wide as it but at most 2 * half_width * ball radius (arms merged
/// into the segment widen its moments, not the ball). Vertically: the figure's height H runs from the highest
/// contour vertex within +- head_band radii of the ball's column (the head: arms raised beside it do not count)
/// to the lowest contour vertex (the feet); the torso spans [top, bottom] * H below the head's top.
/// Then, with run_weight > 0, each side moves towards the silhouette's run through the box's centre column over
/// the box's rows (the figure's inside between the nearest contour crossings left and right): the left end's
/// (1 - run_quantile) quantile and the right end's run_quantile quantile, weighted run_weight against the side.
/// A figure whose thick part (Segmentation::body_axis) leans more than lean_min_angle gets that box in a frame
/// turned upright about the ball, centred on the ball and as wide as the cap; the result is its bounding box.
/// Returns an empty rect (and index -1) when no segment has a ball or the contours are empty.
/// The figure height a proportion box is measured against: at least `standing` [px]; `measured` (optional)
/// receives the figure's own top, bottom and its ball centre's y (in the box's frame: the body's when leaning).
struct FigureHeight
{
  float standing = 0.f;
  cv::Vec3f* measured = nullptr;
};
cv::Rect2f bodyProportionBox(const Segmentation& segmentation, const TrackerParams& params, int* index = nullptr,
                             const FigureHeight& height = FigureHeight());

/// A figure whose lowest point stays put while it gets shorter bends its knees (squats, sits down): its torso
/// keeps its length, so its box is measured against the height it stood at. Feet that move (walking, hopping)
/// or a figure under half that height start it again.
class StandingHeight
{
public:
  /// The height [px] to measure this frame's box against, given the figure's top and bottom (image y, down) and
  /// bend_tolerance (0: off, the figure's own height).
  float update(float top, float bottom, float ball_y, float tolerance);
  void reset();

private:
  float height_ = 0.f, bottom_ = 0.f, ball_y_ = 0.f;  ///< standing height, its lowest point and its ball's centre
};

/// The torso box of a leaning figure in the body's own frame: `box` is upright in the frame of the image turned by
/// -lean [rad] about `pivot` (its thick part's ball). lean 0 (and an empty box) for a figure that stands upright
/// within lean_min_angle, whose box bodyProportionBox gives in the image's frame.
struct LeaningBox
{
  cv::Rect2f box;
  cv::Point2f pivot;
  float lean = 0.f;
};
LeaningBox leaningTorsoBox(const Segmentation& segmentation, const TrackerParams& params);

/// One frame of the back window.
struct WindowEntry
{
  double stamp = 0.0;
  double area = 0.0;
  double confidence = 0.0;
  cv::Rect2f box;
};

class TorsoTracker
{
public:
  explicit TorsoTracker(const TrackerParams& params = TrackerParams());

  /// Changes parameters; a change of the window size resets the window.
  void setParams(const TrackerParams& params);
  const TrackerParams& params() const { return params_; }

  /// One frame: the segmentation of the current frame (segments sorted by area) at time `stamp` [s].
  /// A stamp earlier than the previous one resets the tracker first (estimate.reset = true).
  TorsoEstimate update(const Segmentation& segmentation, double stamp);

  void reset();
  const std::deque<WindowEntry>& window() const { return window_; }

  /// The figure's translation found by matching this frame (update's steps, public for their helpers).
  struct MatchStep
  {
    cv::Point shift;
    double factor = 1.0;  ///< confidence factor of the match's distance
    bool good = false;    ///< the match is within max_match_distance
  };
  /// This frame's entry of the back window and its area confidence (0: not measured).
  struct Measurement
  {
    WindowEntry entry;
    double confidence = 0.0;
    bool measured = false;
  };

private:
  using Contours = std::vector<std::vector<cv::Point2f>>;
  cv::Rect2f standingBox(const Segmentation& seg, int* index);
  bool skipFrame(const Segmentation& segmentation, double stamp, TorsoEstimate& est);
  MatchStep matchFigure(const Segmentation& segmentation, const Contours& contours, TorsoEstimate& est);
  Measurement measure(const std::vector<Segment>& segs, int first, int second, double stamp, TorsoEstimate& est);
  bool pushWindow(const WindowEntry& entry);
  cv::Rect2f windowBox(const Contours& contours) const;
  cv::Rect2f smoothedBox(const cv::Rect2f& aligned, double stamp);

  TrackerParams params_;
  StandingHeight standing_;
  std::deque<WindowEntry> window_;
  double last_stamp_ = 0.0;
  bool has_stamp_ = false;
  int missed_frames_ = 0;
  std::vector<cv::Point2f> model_vertices_;  ///< the torso vertices of the last accepted frame

  TorsoEstimate initialise(const Segmentation& segmentation, int largest, double stamp);
  const cv::Rect2f& modelBox(const Segment& s) const
  {
    return params_.box_model == BoxModel::Equivalent && s.core_box.area() > 0.f ? s.core_box : s.box;
  }
  std::deque<cv::Rect2f> aligned_;     ///< pre-smoothing output box per window entry, for the regression
  std::deque<cv::Point2f> motion_at_;  ///< motion_ when each window entry was observed
  cv::Point2f motion_;                 ///< figure translation accumulated by matching since initialisation
  cv::Point last_shift_;               ///< last frame-to-frame translation: the constant-velocity prediction
  cv::Rect2f model_box_;               ///< the box model_vertices_ were cut with (last reported box)
  DistanceMap map_;                    ///< reused every frame
  std::vector<double> areas_scratch_;
};

}  // namespace torso_tracker
