// Camera front end: an ordinary camera image -> the 0/255 silhouette the torso tracker needs.
// ROS-free: OpenCV only (video module: BackgroundSubtractorMOG2 / BackgroundSubtractorKNN).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/video/background_segm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace torso_tracker
{

enum class BackgroundMethod
{
  MOG2 = 0,  ///< Zivkovic's adaptive Gaussian mixture (cv::BackgroundSubtractorMOG2)
  KNN = 1    ///< Zivkovic & van der Heijden's K-nearest-neighbours model (cv::BackgroundSubtractorKNN)
};

struct BackgroundSubtractionParams
{
  BackgroundMethod method = BackgroundMethod::MOG2;
  int history = 300;                ///< frames that make up the background model (1..100000)
  double var_threshold = 16.0;      ///< MOG2: squared Mahalanobis distance for "matches the background" (> 0)
  double dist2_threshold = 400.0;   ///< KNN: squared distance to a sample for "close to it" (> 0)
  bool remove_shadows = true;       ///< classify shadows (darker, same chromaticity) and drop them
  double shadow_threshold = 0.5;    ///< darkest brightness ratio still taken for a shadow (0 < tau < 1)
  double learning_rate = -1.0;      ///< -1: automatic (1 / min(frames seen, history)); 0: frozen; else 0..1
  int open_size = 3;                ///< elliptic opening (removes speckle) [px]; 0 or 1 = none
  int close_size = 7;               ///< elliptic closing after the opening (fills cracks) [px]; 0 or 1 = none
  /// Last, an opening by a vertical line of this many px: foreground thinner than that from top to bottom (a
  /// barrier tape or a wire across the scene) is dropped, and with it the bridge it makes between people's heads.
  /// People, upright, keep their shape. 0 or 1 = none.
  int open_vertical = 0;
  /// Robust start: the first background is the per-pixel median of this many frames (every init_stride-th
  /// frame from the start), so people in view from the first frame who move are not learnt into it. While
  /// the samples are being taken, the silhouette is the difference to the median of the samples so far.
  /// 0 = off: the model learns from the first frame on (a person already there leaves a ghost).
  int init_frames = 0;
  int init_stride = 1;              ///< frames between two samples of the initial median (1..1000)
  /// The model works on the image scaled down to this width when it is wider (768x576 at 384: a quarter of the
  /// pixels, 4x faster); its mask is scaled back (smoothly) to the input size before the opening and closing,
  /// which stay in input pixels. 0 = always the input size.
  int model_width = 0;
  /// People who stop: the model is not updated where the previous frame's foreground was (grown by a few
  /// pixels) for up to this many frames in a row per pixel; there the frame is classified against the last
  /// background seen. A lasting change (a parked car) is learnt after that. 0 = off: the model learns
  /// everything at learning_rate (a person standing still is absorbed after about 0.1 / learning_rate frames).
  int hold_still_frames = 0;
};

/// Empty when the parameters are usable; otherwise what is wrong with them.
std::string validateBackgroundParams(const BackgroundSubtractionParams& p);

/// The raw mask value MOG2 and KNN give to shadow pixels.
constexpr uint8_t kShadowValue = 127;

/// Keeps a background model of a camera stream and turns each frame into a silhouette.
/// Not thread-safe: one instance per stream, called from one thread at a time.
class BackgroundSubtraction
{
public:
  /// Throws std::invalid_argument if `params` fail validateBackgroundParams().
  explicit BackgroundSubtraction(const BackgroundSubtractionParams& params = BackgroundSubtractionParams());

  /// Changes the parameters. Method, history and shadow detection rebuild the model (it learns again
  /// from the next frame); the thresholds, the learning rate and the morphology apply to the existing
  /// model. Returns the validation error and keeps the old parameters when they are invalid.
  std::string setParams(const BackgroundSubtractionParams& params);
  const BackgroundSubtractionParams& params() const { return params_; }

  /// Feeds one frame (CV_8UC3 BGR or CV_8UC1 grey) to the model and writes the silhouette into
  /// `silhouette`: CV_8UC1, 255 = foreground, 0 = background and shadow, opened and closed.
  /// If `raw` is given it receives the subtractor's own mask before shadow removal and morphology
  /// (0 background, 127 shadow, 255 foreground). A frame whose size or channel count differs from the
  /// previous one restarts the model. Throws std::invalid_argument for an empty image or another type.
  void apply(const cv::Mat& image, cv::Mat& silhouette, cv::Mat* raw = nullptr);

  /// Starts the model from the per-pixel median of `frames` (same size and type, CV_8UC3 or CV_8UC1; e.g.
  /// frames sampled from a whole recording, offline): the next apply() classifies against it at once.
  /// Throws std::invalid_argument for an empty list, empty frames or frames of different size or type.
  void prime(const std::vector<cv::Mat>& frames);

  /// Forgets the background: the next frame starts a new model.
  void reset();

  /// True once the model has a background (primed, or init_frames samples taken, or init_frames 0 and one
  /// frame seen).
  bool initialised() const { return initialised_; }

  /// Frames fed to the current model since it was (re)built.
  uint64_t framesSeen() const { return frames_seen_; }

private:
  void build();
  void applyThresholds();
  void seed(const cv::Mat& background);
  void bootstrap(const cv::Mat& image);
  cv::Mat scaled(const cv::Mat& image) const;
  void applyModel(const cv::Mat& work);
  void updateStill(const cv::Mat& work);
  void toInputSize(const cv::Size& size, cv::Mat& silhouette, cv::Mat* raw) const;

  BackgroundSubtractionParams params_;
  cv::Ptr<cv::BackgroundSubtractor> model_;
  cv::Size size_;
  int type_ = -1;
  uint64_t frames_seen_ = 0;
  cv::Mat raw_;
  bool initialised_ = false;
  std::vector<cv::Mat> samples_;  ///< the initial median's frames so far (while !initialised_)
  cv::Mat median_;                ///< their per-pixel median
  cv::Mat background_;            ///< hold_still_frames: the background last seen, per pixel (working scale)
  cv::Mat still_;                 ///< hold_still_frames: consecutive foreground frames per pixel (CV_16U)
};

/// Per-pixel median of equally sized frames of one type (CV_8UC1 or CV_8UC3); the lower middle value for
/// an even count. Throws std::invalid_argument for an empty list or mixed sizes or types.
cv::Mat medianImage(const std::vector<cv::Mat>& frames);

/// Per pixel, the median of the largest group of frames that agree there (every channel within `radius` of one
/// frame's value, the frame with most such partners): the background where people stand in fewer frames than it
/// shows but in more than half of them together (a group at a lamp post and others walking past). Same checks
/// as medianImage, and std::invalid_argument for a negative radius.
cv::Mat densestMedianImage(const std::vector<cv::Mat>& frames, int radius);

/// The background model's classification of `image` against one background image, as MOG2 does it against
/// a single Gaussian of variance `variance`: 255 where the squared colour distance exceeds
/// var_threshold * variance, 127 (shadow) where the pixel is darker than the background by a ratio in
/// [shadow_threshold, 1] and near its colour scaled by that ratio (when `shadows`), else 0.
cv::Mat differenceMask(const cv::Mat& image, const cv::Mat& background, double var_threshold, double variance,
                       bool shadows, double shadow_threshold);

/// A BGR picture of what the front end did: the frame, foreground tinted green with its outline,
/// shadow pixels tinted blue. `raw` is the mask from BackgroundSubtraction::apply(..., &raw).
cv::Mat drawSilhouetteDebug(const cv::Mat& image, const cv::Mat& raw, const cv::Mat& silhouette);

}  // namespace torso_tracker
