// Depth front end: learnt background depth, a depth-growing margin, range limits, speckle removal.
#include <torso_tracker/depth_silhouette.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace torso_tracker
{
namespace
{
bool finite(double v) { return std::isfinite(v); }

cv::Mat kernelOf(int size)
{
  return size > 1 ? cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size)) : cv::Mat();
}

// The raw value of one pixel in metres; 0 when invalid. uint16: 0 is the drivers' "no return".
inline float toMetres(uint16_t v, float scale) { return v * scale; }
inline float toMetres(float v, float scale)
{
  const float z = v * scale;
  return (z > 0.0f && z < 1e6f) ? z : 0.0f;  // NaN and inf fail both
}
}  // namespace

std::string validateDepthSilhouetteParams(const DepthSilhouetteParams& p)
{
  if (!finite(p.min_range) || !finite(p.max_range) || p.min_range <= 0 || p.max_range <= p.min_range)
    return "need 0 < min_range < max_range";
  if (!finite(p.margin_base) || !finite(p.margin_quadratic) || p.margin_base < 0 || p.margin_quadratic < 0)
    return "margins must be finite and >= 0";
  if (p.init_frames < 1 || p.init_frames > 1000 || p.init_stride < 1 || p.init_stride > 1000)
    return "init_frames and init_stride must be in 1..1000";
  if (!finite(p.background_quantile) || p.background_quantile < 0.5 || p.background_quantile > 1.0)
    return "background_quantile must be in [0.5, 1]";
  if (!finite(p.learning_rate) || p.learning_rate < 0 || p.learning_rate > 1)
    return "learning_rate must be in [0, 1]";
  if (p.open_size < 0 || p.open_size > 51 || p.close_size < 0 || p.close_size > 51)
    return "open_size and close_size must be in 0..51";
  return std::string();
}

DepthSilhouette::DepthSilhouette(const DepthSilhouetteParams& params)
{
  const std::string error = setParams(params);
  if (!error.empty())
    throw std::invalid_argument("DepthSilhouette: " + error);
}

std::string DepthSilhouette::setParams(const DepthSilhouetteParams& params)
{
  const std::string error = validateDepthSilhouetteParams(params);
  if (!error.empty())
    return error;
  const bool relearn = params.init_frames != params_.init_frames || params.init_stride != params_.init_stride;
  params_ = params;
  open_kernel_ = kernelOf(params_.open_size);
  close_kernel_ = kernelOf(params_.close_size);
  cross_kernel_ = cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3));
  if (relearn)
    reset();
  return std::string();
}

void DepthSilhouette::reset()
{
  size_ = cv::Size();
  frames_ = 0;
  samples_taken_ = 0;
  initialised_ = false;
  samples_.release();
  background_.release();
}

void DepthSilhouette::apply(const cv::Mat& depth, cv::Mat& silhouette)
{
  if (depth.empty() || (depth.type() != CV_16UC1 && depth.type() != CV_32FC1))
    throw std::invalid_argument("DepthSilhouette::apply: need a non-empty CV_16UC1 (mm) or CV_32FC1 (m) image");
  if (depth.size() != size_)
  {
    reset();
    size_ = depth.size();
    background_.create(size_, CV_32FC1);
    background_.setTo(0);
    samples_.create(params_.init_frames, size_.area(), CV_32FC1);
    mask_.create(size_, CV_8UC1);
    invalid_.create(size_, CV_8UC1);
  }
  const bool u16 = depth.type() == CV_16UC1;
  if (!initialised_ && frames_ % static_cast<uint64_t>(params_.init_stride) == 0)
  {
    if (u16)
      sample<uint16_t>(depth, 0.001f);
    else
      sample<float>(depth, 1.0f);
  }
  ++frames_;
  if (u16)
    classify<uint16_t>(depth, 0.001f);
  else
    classify<float>(depth, 1.0f);
  if (!initialised_ && samples_taken_ >= params_.init_frames)
    finishLearning();
  silhouette.create(size_, CV_8UC1);
  clean(silhouette);
}

// While learning: one more row of samples, and the background so far is the farthest valid sample.
template <typename T>
void DepthSilhouette::sample(const cv::Mat& depth, float scale)
{
  float* row = samples_.ptr<float>(samples_taken_++);
  for (int r = 0; r < size_.height; ++r)
  {
    const T* in = depth.ptr<T>(r);
    float* bg = background_.ptr<float>(r);
    for (int c = 0; c < size_.width; ++c)
    {
      const float z = toMetres(in[c], scale);
      row[r * size_.width + c] = z;
      bg[c] = std::max(bg[c], z);
    }
  }
}

// The background per pixel: the background_quantile of its valid samples (0 when none was valid).
void DepthSilhouette::finishLearning()
{
  std::vector<float> values;
  values.reserve(static_cast<size_t>(samples_taken_));
  float* bg = background_.ptr<float>(0);  // continuous: created by create()
  for (int i = 0; i < size_.area(); ++i)
  {
    values.clear();
    for (int s = 0; s < samples_taken_; ++s)
    {
      const float z = samples_.at<float>(s, i);
      if (z > 0.0f)
        values.push_back(z);
    }
    if (values.empty())
    {
      bg[i] = 0.0f;
      continue;
    }
    const size_t k = static_cast<size_t>(std::lround(params_.background_quantile * (values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
    bg[i] = values[k];
  }
  samples_.release();
  initialised_ = true;
}

// Foreground where valid, in range and closer than the background by the margin; the background
// follows the depth elsewhere (after learning).
template <typename T>
void DepthSilhouette::classify(const cv::Mat& depth, float scale)
{
  const float lo = static_cast<float>(params_.min_range), hi = static_cast<float>(params_.max_range);
  const float a = static_cast<float>(params_.margin_base), b = static_cast<float>(params_.margin_quadratic);
  const float rate = initialised_ ? static_cast<float>(params_.learning_rate) : 0.0f;
  const uint8_t unknown_fg = params_.unknown_is_foreground ? 255 : 0;
  for (int r = 0; r < size_.height; ++r)
  {
    const T* in = depth.ptr<T>(r);
    float* bg = background_.ptr<float>(r);
    uint8_t* out = mask_.ptr<uint8_t>(r);
    uint8_t* hole = invalid_.ptr<uint8_t>(r);
    for (int c = 0; c < size_.width; ++c)
    {
      const float z = toMetres(in[c], scale);
      const float margin = a + b * z * z;
      uint8_t fg = 0;
      hole[c] = z <= 0.0f ? 255 : 0;
      if (z <= 0.0f)
        fg = 0;  // no return: never foreground, the background keeps its value
      else if (bg[c] <= 0.0f)
        fg = (z >= lo && z <= hi) ? unknown_fg : 0;
      else if (bg[c] - z > margin)
        fg = (z >= lo && z <= hi) ? 255 : 0;
      else if (z - bg[c] > margin && initialised_)
        bg[c] = z;  // what stood here left: the background behind it is revealed
      else
        bg[c] += rate * (z - bg[c]);
      out[c] = fg;
    }
  }
}

void DepthSilhouette::clean(cv::Mat& silhouette)
{
  const cv::Point anchor(-1, -1);
  if (!open_kernel_.empty())
    cv::morphologyEx(mask_, morph_, cv::MORPH_OPEN, open_kernel_, anchor, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  else
    mask_.copyTo(morph_);
  if (!close_kernel_.empty())
    cv::morphologyEx(morph_, silhouette, cv::MORPH_CLOSE, close_kernel_, anchor, 1, cv::BORDER_CONSTANT,
                     cv::Scalar(0));
  else
    morph_.copyTo(silhouette);
  if (params_.fill_edge_holes)
  {
    cv::dilate(silhouette, morph_, cross_kernel_, anchor, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::bitwise_and(morph_, invalid_, morph_);
    cv::bitwise_or(silhouette, morph_, silhouette);
  }
}

}  // namespace torso_tracker
