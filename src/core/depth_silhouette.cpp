// Depth front end: learnt background depth, a depth-growing margin, range limits, speckle removal.
#include <torso_tracker/depth_silhouette.hpp>

#include "depth_classify.hpp"

#include <opencv2/core/hal/intrin.hpp>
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
  bit_cleaning_ = (open_kernel_.empty() || kernelRuns(open_kernel_, &open_runs_)) &&
                  (close_kernel_.empty() || kernelRuns(close_kernel_, &close_runs_)) &&
                  kernelRuns(cross_kernel_, &cross_runs_);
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

namespace
{
using depth_detail::ClassifyConstants;

// One pixel: foreground where valid, in range and closer than the background by the margin a + b z^2; the
// background follows the depth elsewhere (after learning). Returns the mask value; writes `hole`.
inline uint8_t classifyPixel(float z, float& bg, uint8_t& hole, const ClassifyConstants& k)
{
  const float margin = k.a + k.b * z * z;
  hole = z <= 0.0f ? 255 : 0;
  if (z <= 0.0f)
    return 0;  // no return: never foreground, the background keeps its value
  if (bg <= 0.0f)
    return (z >= k.lo && z <= k.hi) ? k.unknown_fg : 0;
  if (bg - z > margin)
    return (z >= k.lo && z <= k.hi) ? 255 : 0;
  if (z - bg > margin && k.initialised)
    bg = z;  // what stood here left: the background behind it is revealed
  else
    bg += k.rate * (z - bg);
  return 0;
}

#if CV_SIMD128
// The lane constants of classifyLanes.
struct LaneConstants
{
  explicit LaneConstants(const ClassifyConstants& k)
    : lo(cv::v_setall_f32(k.lo)), hi(cv::v_setall_f32(k.hi)), a(cv::v_setall_f32(k.a)), b(cv::v_setall_f32(k.b)),
      rate(cv::v_setall_f32(k.rate)), sign(cv::v_setall_f32(-0.0f)),
      unknown_fg(cv::v_reinterpret_as_f32(cv::v_setall_u32(k.unknown_fg ? ~0u : 0u))),
      init(cv::v_reinterpret_as_f32(cv::v_setall_u32(k.initialised ? ~0u : 0u)))
  {
  }
  cv::v_float32x4 lo, hi, a, b, rate, sign, unknown_fg, init;
};

// The rules of classifyPixel on 4 pixels at once, branch-free, with the same float operations (so the same
// results: bg - z is exactly -(z - bg)); returns the foreground lanes (all bits set) and updates `bg`.
inline cv::v_float32x4 classifyLanes(const cv::v_float32x4& z, cv::v_float32x4& bg, const LaneConstants& k)
{
  using namespace cv;
  const v_float32x4 zero = v_setzero_f32();
  const v_float32x4 margin = k.a + k.b * z * z;
  const v_float32x4 d = z - bg;
  const v_float32x4 known = bg > zero;
  const v_float32x4 closer = d < (margin ^ k.sign);  // bg - z > margin
  // In range implies a valid return (lo > 0).
  const v_float32x4 fg = (z >= k.lo) & (z <= k.hi) & ((known & closer) | (k.unknown_fg & ~known));
  const v_float32x4 follow = (z > zero) & known & ~closer;  // valid, known, not closer
  const v_float32x4 revealed = follow & (d > margin) & k.init;
  bg = v_select(revealed, z, v_select(follow, bg + k.rate * d, bg));
  return fg;
}

// 4 depths in metres, 0 where invalid: 16UC1 (4 of 8 widened values) or 32FC1.
inline cv::v_float32x4 lanesToMetres(const cv::v_uint32x4& raw, float scale)
{
  return cv::v_cvt_f32(cv::v_reinterpret_as_s32(raw)) * cv::v_setall_f32(scale);
}
inline cv::v_float32x4 lanesToMetres(const cv::v_float32x4& raw, float scale)
{
  const cv::v_float32x4 z = raw * cv::v_setall_f32(scale);
  const cv::v_float32x4 ok = (z > cv::v_setzero_f32()) & (z < cv::v_setall_f32(1e6f));  // false for NaN
  return cv::v_select(ok, z, cv::v_setzero_f32());
}

// 16 depths of a row in metres (4 lanes each).
inline void load16(const uint16_t* in, float scale, cv::v_float32x4 z[4])
{
  cv::v_uint32x4 w[4];
  cv::v_expand(cv::v_load(in), w[0], w[1]);
  cv::v_expand(cv::v_load(in + 8), w[2], w[3]);
  for (int i = 0; i < 4; ++i)
    z[i] = lanesToMetres(w[i], scale);
}
inline void load16(const float* in, float scale, cv::v_float32x4 z[4])
{
  for (int i = 0; i < 4; ++i)
    z[i] = lanesToMetres(cv::v_load(in + 4 * i), scale);
}

// Pixels [0, n - n % 16) of a row; returns how many were done.
template <typename T>
int classifyRowSimd(const T* in, float* bg, uint8_t* out, uint8_t* hole, int n, float scale,
                    const ClassifyConstants& k)
{
  using namespace cv;
  const LaneConstants lanes(k);
  int c = 0;
  for (; c + 16 <= n; c += 16)
  {
    v_float32x4 z[4], fg[4], valid[4];
    load16(in + c, scale, z);
    for (int i = 0; i < 4; ++i)
    {
      v_float32x4 b = v_load(bg + c + 4 * i);
      fg[i] = classifyLanes(z[i], b, lanes);
      v_store(bg + c + 4 * i, b);
      valid[i] = z[i] > v_setzero_f32();
    }
    v_store(out + c, v_pack_b(v_reinterpret_as_u32(fg[0]), v_reinterpret_as_u32(fg[1]), v_reinterpret_as_u32(fg[2]),
                              v_reinterpret_as_u32(fg[3])));
    if (hole)
      v_store(hole + c, ~v_pack_b(v_reinterpret_as_u32(valid[0]), v_reinterpret_as_u32(valid[1]),
                                  v_reinterpret_as_u32(valid[2]), v_reinterpret_as_u32(valid[3])));
  }
  return c;
}
#else
template <typename T>
int classifyRowSimd(const T*, float*, uint8_t*, uint8_t*, int, float, const ClassifyConstants&)
{
  return 0;
}
#endif
}  // namespace

// Every pixel by the rules of classifyPixel: 32 at a time with AVX2 (when the CPU has it), then 16 at a time
// with the baseline SIMD, the rest one by one.
template <typename T>
void DepthSilhouette::classify(const cv::Mat& depth, float scale)
{
  const ClassifyConstants k{static_cast<float>(params_.min_range),
                            static_cast<float>(params_.max_range),
                            static_cast<float>(params_.margin_base),
                            static_cast<float>(params_.margin_quadratic),
                            initialised_ ? static_cast<float>(params_.learning_rate) : 0.0f,
                            initialised_,
                            static_cast<uint8_t>(params_.unknown_is_foreground ? 255 : 0)};
  const bool avx2 = depth_detail::avx2Available();
  for (int r = 0; r < size_.height; ++r)
  {
    const T* in = depth.ptr<T>(r);
    float* bg = background_.ptr<float>(r);
    uint8_t* out = mask_.ptr<uint8_t>(r);
    uint8_t* hole = params_.fill_edge_holes ? invalid_.ptr<uint8_t>(r) : nullptr;  // only fill_edge_holes reads it
    uint8_t no_hole = 0;
    int c = avx2 ? depth_detail::classifyRowAvx2(in, bg, out, hole, size_.width, scale, k) : 0;
    c += classifyRowSimd(in + c, bg + c, out + c, hole ? hole + c : nullptr, size_.width - c, scale, k);
    for (; c < size_.width; ++c)
      out[c] = classifyPixel(toMetres(in[c], scale), bg[c], hole ? hole[c] : no_hole, k);
  }
}

void DepthSilhouette::clean(cv::Mat& silhouette)
{
  if (bit_cleaning_)
    cleanBits(silhouette);
  else
    cleanOpenCv(silhouette);
}

// The opening, the closing and fill_edge_holes on bit images: the same pixels as cleanOpenCv.
void DepthSilhouette::cleanBits(cv::Mat& silhouette)
{
  BitImage* cur = &bits_[0];
  BitImage* other = &bits_[1];
  if (cur->size() != size_)
    for (BitImage& b : bits_)
      b.create(size_);
  cur->fromMask(mask_);
  const auto step = [&](const KernelRuns& k, bool dilate) {
    morphBits(*cur, *other, k, dilate, scratch_);
    std::swap(cur, other);
  };
  if (!open_kernel_.empty())
  {
    step(open_runs_, false);
    step(open_runs_, true);
  }
  if (!close_kernel_.empty())
  {
    step(close_runs_, true);
    step(close_runs_, false);
  }
  if (params_.fill_edge_holes)
  {
    if (invalid_bits_.size() != size_)
      invalid_bits_.create(size_);
    invalid_bits_.fromMask(invalid_);
    morphBits(*cur, *other, cross_runs_, true, scratch_);
    for (int r = 0; r < size_.height; ++r)
    {
      uint64_t* s = cur->row(r);
      const uint64_t *grown = other->row(r), *hole = invalid_bits_.row(r);
      for (int w = 0; w < cur->words(); ++w)
        s[w] |= grown[w] & hole[w];
    }
  }
  cur->toMask(silhouette);
}

void DepthSilhouette::cleanOpenCv(cv::Mat& silhouette)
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
