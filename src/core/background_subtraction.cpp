#include <torso_tracker/background_subtraction.hpp>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace torso_tracker
{

std::string validateBackgroundParams(const BackgroundSubtractionParams& p)
{
  std::ostringstream e;
  if (p.method != BackgroundMethod::MOG2 && p.method != BackgroundMethod::KNN)
    e << "unknown method " << static_cast<int>(p.method);
  else if (p.history < 1 || p.history > 100000)
    e << "history " << p.history << " outside 1..100000";
  else if (!(p.var_threshold > 0.0) || !std::isfinite(p.var_threshold))
    e << "var_threshold " << p.var_threshold << " must be > 0";
  else if (!(p.dist2_threshold > 0.0) || !std::isfinite(p.dist2_threshold))
    e << "dist2_threshold " << p.dist2_threshold << " must be > 0";
  else if (!(p.shadow_threshold > 0.0 && p.shadow_threshold < 1.0))
    e << "shadow_threshold " << p.shadow_threshold << " outside (0, 1)";
  else if (!(p.learning_rate == -1.0 || (p.learning_rate >= 0.0 && p.learning_rate <= 1.0)))
    e << "learning_rate " << p.learning_rate << " must be -1 (automatic) or in 0..1";
  else if (p.open_size < 0 || p.open_size > 51)
    e << "open_size " << p.open_size << " outside 0..51";
  else if (p.close_size < 0 || p.close_size > 51)
    e << "close_size " << p.close_size << " outside 0..51";
  else if (p.open_vertical < 0 || p.open_vertical > 51)
    e << "open_vertical " << p.open_vertical << " outside 0..51";
  else if (p.init_frames < 0 || p.init_frames > 200)
    e << "init_frames " << p.init_frames << " outside 0..200";
  else if (p.init_stride < 1 || p.init_stride > 1000)
    e << "init_stride " << p.init_stride << " outside 1..1000";
  else if (p.hold_still_frames < 0 || p.hold_still_frames > 100000)
    e << "hold_still_frames " << p.hold_still_frames << " outside 0..100000";
  else if (p.model_width != 0 && (p.model_width < 16 || p.model_width > 8192))
    e << "model_width " << p.model_width << " must be 0 or in 16..8192";
  return e.str();
}

BackgroundSubtraction::BackgroundSubtraction(const BackgroundSubtractionParams& params) : params_(params)
{
  const std::string error = validateBackgroundParams(params);
  if (!error.empty())
    throw std::invalid_argument("BackgroundSubtraction: " + error);
  build();
}

std::string BackgroundSubtraction::setParams(const BackgroundSubtractionParams& params)
{
  const std::string error = validateBackgroundParams(params);
  if (!error.empty())
    return error;
  const bool rebuild = params.method != params_.method || params.history != params_.history ||
                       params.remove_shadows != params_.remove_shadows || params.model_width != params_.model_width ||
                       params.hold_still_frames != params_.hold_still_frames ||
                       (!initialised_ && (params.init_frames != params_.init_frames ||
                                          params.init_stride != params_.init_stride));
  params_ = params;
  if (rebuild)
    build();
  else
    applyThresholds();
  return std::string();
}

void BackgroundSubtraction::build()
{
  if (params_.method == BackgroundMethod::MOG2)
    model_ = cv::createBackgroundSubtractorMOG2(params_.history, params_.var_threshold, params_.remove_shadows);
  else
    model_ = cv::createBackgroundSubtractorKNN(params_.history, params_.dist2_threshold, params_.remove_shadows);
  applyThresholds();
  size_ = cv::Size();
  type_ = -1;
  frames_seen_ = 0;
  initialised_ = false;
  samples_.clear();
  median_.release();
  background_.release();
  still_.release();
}

void BackgroundSubtraction::applyThresholds()
{
  if (auto mog = model_.dynamicCast<cv::BackgroundSubtractorMOG2>())
  {
    mog->setVarThreshold(params_.var_threshold);
    mog->setShadowThreshold(params_.shadow_threshold);
    mog->setShadowValue(kShadowValue);
  }
  else if (auto knn = model_.dynamicCast<cv::BackgroundSubtractorKNN>())
  {
    knn->setDist2Threshold(params_.dist2_threshold);
    knn->setShadowThreshold(params_.shadow_threshold);
    knn->setShadowValue(kShadowValue);
  }
}

void BackgroundSubtraction::reset() { build(); }

namespace
{
void morph(cv::Mat& mask, int op, int size)
{
  if (size <= 1)
    return;
  const cv::Mat element = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size));
  // BORDER_CONSTANT 0: a figure cut by the image border is not grown along it by the closing.
  cv::morphologyEx(mask, mask, op, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
}
}  // namespace

// MOG2's initial variance of a new Gaussian (OpenCV's default varInit): the bootstrap's difference test uses it,
// so the silhouettes before and after the model is seeded agree.
constexpr double kInitialVariance = 15.0;

namespace
{
// Both medians take one size and type of 8-bit grey or colour frames.
void checkFrames(const std::vector<cv::Mat>& frames, const std::string& who)
{
  if (frames.empty() || frames.front().empty())
    throw std::invalid_argument(who + ": no frames");
  const cv::Mat& first = frames.front();
  for (const cv::Mat& f : frames)
    if (f.size() != first.size() || f.type() != first.type() || (f.type() != CV_8UC1 && f.type() != CV_8UC3))
      throw std::invalid_argument(who + ": frames must all be CV_8UC1 or all CV_8UC3 of one size");
}
}  // namespace

cv::Mat medianImage(const std::vector<cv::Mat>& frames)
{
  checkFrames(frames, "medianImage");
  const cv::Mat& first = frames.front();
  cv::Mat out(first.size(), first.type());
  const int values = first.cols * first.channels();
  const size_t n = frames.size(), middle = (n - 1) / 2;
  cv::parallel_for_(cv::Range(0, first.rows), [&](const cv::Range& rows) {
    std::vector<uchar> v(n);
    std::vector<const uchar*> src(n);
    for (int y = rows.start; y < rows.end; ++y)
    {
      for (size_t k = 0; k < n; ++k)
        src[k] = frames[k].ptr<uchar>(y);
      uchar* dst = out.ptr<uchar>(y);
      for (int x = 0; x < values; ++x)
      {
        for (size_t k = 0; k < n; ++k)
          v[k] = src[k][x];
        std::nth_element(v.begin(), v.begin() + static_cast<long>(middle), v.end());
        dst[x] = v[middle];
      }
    }
  });
  return out;
}

namespace
{
constexpr size_t kDensestPartners = 15;

// One thread's work space for rows of the densest median: every sample's channels apart (planar), so that the
// partner test runs over a row's columns in loops the compiler vectorises (a sample per pixel, as before, took
// 57 % of a 60-frame `track_bag --camera` run in priming alone).
struct DensestRows
{
  std::vector<uchar> planes;  ///< sample i, channel k: `cols` bytes from (i * c + k) * cols
  std::vector<uchar> count, best_count;
  std::vector<uint32_t> best;  ///< per column: the first sample with the most partners
  std::vector<uint32_t> group;
};

// 1 when bytes a and b differ by at most r (written so that the compiler vectorises the loops calling it).
inline uchar within(uchar a, uchar b, uchar r)
{
  const uchar hi = std::max(a, b), lo = std::min(a, b);
  const uchar d = static_cast<uchar>(hi - lo);
  return static_cast<uchar>(d <= r);
}

// count[x] += 1 where samples i and j are within r of each other in every channel (1 or 3) at column x.
void addPartners(const DensestRows& s, size_t i, size_t j, int c, int cols, uchar r, uchar* count)
{
  const size_t w = static_cast<size_t>(cols);
  const uchar* a = &s.planes[i * static_cast<size_t>(c) * w];
  const uchar* b = &s.planes[j * static_cast<size_t>(c) * w];
  if (c == 1)
    for (int x = 0; x < cols; ++x)
      count[x] = static_cast<uchar>(count[x] + within(a[x], b[x], r));
  else
    for (int x = 0; x < cols; ++x)
      count[x] = static_cast<uchar>(count[x] + (within(a[x], b[x], r) & within(a[w + x], b[w + x], r) &
                                                within(a[2 * w + x], b[2 * w + x], r)));
}

// Per column, the sample with the most partners among every step-th sample (at most kDensestPartners: the group is
// as large there, at a fraction of the cost); the first of equals.
void densestSamples(DensestRows& s, size_t n, int c, int cols, uchar r)
{
  const size_t step = (n + kDensestPartners - 1) / kDensestPartners;
  for (size_t i = 0; i < n; ++i)
  {
    std::fill(s.count.begin(), s.count.end(), uchar(0));
    for (size_t j = 0; j < n; j += step)
      addPartners(s, i, j, c, cols, r, s.count.data());
    for (int x = 0; x < cols; ++x)
      if (i == 0 || s.count[x] > s.best_count[x])
      {
        s.best_count[x] = s.count[x];
        s.best[x] = static_cast<uint32_t>(i);
      }
  }
}

// One row: per pixel and channel, the median of the samples within r (every channel) of its densest sample.
void densestMedianRow(const std::vector<const uchar*>& src, int cols, int c, uchar r, DensestRows& s,
                      std::vector<uchar>& v, uchar* out)
{
  const size_t n = src.size(), w = static_cast<size_t>(cols);
  s.planes.resize(n * static_cast<size_t>(c) * w);
  s.count.resize(w);
  s.best_count.resize(w);
  s.best.resize(w);
  auto plane = [&](size_t i, int k) { return &s.planes[(i * static_cast<size_t>(c) + k) * w]; };
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < c; ++k)
      for (int x = 0; x < cols; ++x)
        plane(i, k)[x] = src[i][x * c + k];
  densestSamples(s, n, c, cols, r);
  for (int x = 0; x < cols; ++x)
  {
    s.group.clear();  // the samples within r of the densest one, found once for all channels
    for (size_t j = 0, b = s.best[x]; j < n; ++j)
    {
      bool near = true;
      for (int k = 0; k < c && near; ++k)
        near = within(plane(b, k)[x], plane(j, k)[x], r);
      if (near)
        s.group.push_back(static_cast<uint32_t>(j));
    }
    for (int k = 0; k < c; ++k)
    {
      v.clear();
      for (const uint32_t j : s.group)
        v.push_back(plane(j, k)[x]);
      std::nth_element(v.begin(), v.begin() + static_cast<long>((v.size() - 1) / 2), v.end());
      out[x * c + k] = v[(v.size() - 1) / 2];
    }
  }
}
}  // namespace

cv::Mat densestMedianImage(const std::vector<cv::Mat>& frames, int radius)
{
  checkFrames(frames, "densestMedianImage");
  if (radius < 0)
    throw std::invalid_argument("densestMedianImage: radius must be >= 0");
  const cv::Mat& check = frames.front();
  cv::Mat out(check.size(), check.type());
  const int c = check.channels();
  const uchar r = static_cast<uchar>(std::min(radius, 255));  // differences of bytes are at most 255
  cv::parallel_for_(cv::Range(0, check.rows), [&](const cv::Range& rows) {
    std::vector<const uchar*> src(frames.size());
    std::vector<uchar> v;
    v.reserve(frames.size());
    DensestRows work;
    for (int y = rows.start; y < rows.end; ++y)
    {
      for (size_t k = 0; k < frames.size(); ++k)
        src[k] = frames[k].ptr<uchar>(y);
      densestMedianRow(src, check.cols, c, r, work, v, out.ptr<uchar>(y));
    }
  });
  return out;
}

cv::Mat differenceMask(const cv::Mat& image, const cv::Mat& background, double var_threshold, double variance,
                       bool shadows, double shadow_threshold)
{
  CV_Assert(image.size() == background.size() && image.type() == background.type());
  cv::Mat mask(image.size(), CV_8UC1);
  const int c = image.channels();
  const double limit = var_threshold * variance * c / 3.0;  // MOG2 sums the squares over the channels
  for (int y = 0; y < image.rows; ++y)
  {
    const uchar* in = image.ptr<uchar>(y);
    const uchar* bg = background.ptr<uchar>(y);
    uchar* out = mask.ptr<uchar>(y);
    for (int x = 0; x < image.cols; ++x, in += c, bg += c)
    {
      double d2 = 0.0, dot = 0.0, norm = 0.0;
      for (int k = 0; k < c; ++k)
      {
        const double d = static_cast<double>(in[k]) - bg[k];
        d2 += d * d;
        dot += static_cast<double>(in[k]) * bg[k];
        norm += static_cast<double>(bg[k]) * bg[k];
      }
      out[x] = 0;
      if (d2 <= limit)
        continue;
      out[x] = 255;
      const double a = norm > 0.0 ? dot / norm : 0.0;  // brightness ratio along the background colour
      if (!shadows || a < shadow_threshold || a > 1.0)
        continue;
      double off = 0.0;  // distance to the darkened background colour
      for (int k = 0; k < c; ++k)
      {
        const double d = static_cast<double>(in[k]) - a * bg[k];
        off += d * d;
      }
      if (off < limit * a * a)
        out[x] = kShadowValue;
    }
  }
  return mask;
}

void BackgroundSubtraction::seed(const cv::Mat& background)
{
  // A learning rate of 1 restarts the model from this one image.
  cv::Mat ignored;
  model_->apply(background, ignored, 1.0);
  background.copyTo(background_);
  initialised_ = true;
  samples_.clear();
  median_.release();
}

cv::Mat BackgroundSubtraction::scaled(const cv::Mat& image) const
{
  if (params_.model_width <= 0 || image.cols <= params_.model_width)
    return image;
  const double k = static_cast<double>(params_.model_width) / image.cols;
  cv::Mat out;
  cv::resize(image, out, cv::Size(params_.model_width, std::max(1, cvRound(image.rows * k))), 0, 0, cv::INTER_AREA);
  return out;
}

// The model's mask (raw_, at the working scale) -> the 0/255 silhouette and the raw mask at the input size.
void BackgroundSubtraction::toInputSize(const cv::Size& size, cv::Mat& silhouette, cv::Mat* raw) const
{
  // Shadows (127) and background (0) both become 0.
  cv::threshold(raw_, silhouette, kShadowValue, 255, cv::THRESH_BINARY);
  if (raw_.size() != size)
  {
    cv::resize(silhouette, silhouette, size, 0, 0, cv::INTER_LINEAR);  // smooth edges, then binary again
    cv::threshold(silhouette, silhouette, 127, 255, cv::THRESH_BINARY);
  }
  if (raw && raw_.size() != size)
    cv::resize(raw_, *raw, size, 0, 0, cv::INTER_NEAREST);
  else if (raw)
    raw_.copyTo(*raw);
}

// Offline start: two samples of one background pixel differ by the sensor noise and the light's drift, people's
// clothes by more.
constexpr int kDensestRadius = 20;

void BackgroundSubtraction::prime(const std::vector<cv::Mat>& frames)
{
  std::vector<cv::Mat> work;
  work.reserve(frames.size());
  for (const cv::Mat& f : frames)
    work.push_back(f.empty() ? f : scaled(f));
  const cv::Mat background = densestMedianImage(work, kDensestRadius);
  build();
  size_ = frames.front().size();
  type_ = background.type();
  seed(background);
}

// Before the initial median is complete: sample, and classify against the median of the samples so far.
void BackgroundSubtraction::bootstrap(const cv::Mat& image)
{
  if (frames_seen_ % static_cast<uint64_t>(params_.init_stride) == 0)
  {
    samples_.push_back(image.clone());
    median_ = samples_.size() == 1 ? samples_.front() : medianImage(samples_);
  }
  raw_ = differenceMask(image, median_, params_.var_threshold, kInitialVariance, params_.remove_shadows,
                        params_.shadow_threshold);
  if (static_cast<int>(samples_.size()) >= params_.init_frames)
    seed(median_);
}

// The model on one frame. With hold_still_frames, the pixels of the last foreground (grown) that have not been
// foreground for that long yet are shown to the model as the background last seen, so it does not learn a person
// who stops, and they are classified against that background instead.
void BackgroundSubtraction::applyModel(const cv::Mat& work)
{
  initialised_ = true;
  if (params_.hold_still_frames <= 0 || still_.size() != work.size() || background_.size() != work.size() ||
      background_.type() != work.type())
  {
    model_->apply(work, raw_, params_.learning_rate);
    if (params_.hold_still_frames > 0)
      updateStill(work);
    return;
  }
  cv::Mat protect = still_ > 0;
  cv::dilate(protect, protect, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
  protect &= still_ < params_.hold_still_frames;
  if (cv::countNonZero(protect) == 0)
  {
    model_->apply(work, raw_, params_.learning_rate);
    updateStill(work);
    return;
  }
  cv::Mat shown = work.clone();
  background_.copyTo(shown, protect);
  model_->apply(shown, raw_, params_.learning_rate);
  const cv::Rect box = cv::boundingRect(protect);  // the difference test only where it is needed
  const cv::Mat own = differenceMask(work(box), background_(box), params_.var_threshold, kInitialVariance,
                                     params_.remove_shadows, params_.shadow_threshold);
  cv::Mat target = raw_(box);
  own.copyTo(target, protect(box));
  updateStill(work);
}

// Counts the consecutive foreground frames per pixel and keeps the background last seen elsewhere.
void BackgroundSubtraction::updateStill(const cv::Mat& work)
{
  if (still_.size() != work.size())
    still_ = cv::Mat::zeros(work.size(), CV_16UC1);
  if (background_.size() != work.size() || background_.type() != work.type())
    work.copyTo(background_);
  const cv::Mat foreground = raw_ == 255;
  cv::add(still_, cv::Scalar(1), still_, foreground);
  still_.setTo(0, ~foreground);
  cv::Mat blended;  // smoothed a little over frames: one frame's noise would double the difference test's
  cv::addWeighted(background_, 0.75, work, 0.25, 0.0, blended);
  blended.copyTo(background_, raw_ == 0);
  // Held long enough: a lasting change. It is the background from now on (the model learns it too).
  work.copyTo(background_, still_ >= params_.hold_still_frames);
}

void BackgroundSubtraction::apply(const cv::Mat& image, cv::Mat& silhouette, cv::Mat* raw)
{
  if (image.empty())
    throw std::invalid_argument("BackgroundSubtraction: empty image");
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    throw std::invalid_argument("BackgroundSubtraction: image type must be CV_8UC3 or CV_8UC1");
  if (image.size() != size_ || image.type() != type_)
  {
    if (frames_seen_ > 0 || initialised_)
      build();
    size_ = image.size();
    type_ = image.type();
  }
  const cv::Mat work = scaled(image);
  if (!initialised_ && params_.init_frames > 0)
    bootstrap(work);
  else
    applyModel(work);
  ++frames_seen_;
  toInputSize(image.size(), silhouette, raw);
  morph(silhouette, cv::MORPH_OPEN, params_.open_size);
  morph(silhouette, cv::MORPH_CLOSE, params_.close_size);
  if (params_.open_vertical > 1)
    cv::morphologyEx(silhouette, silhouette, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(1, params_.open_vertical)), cv::Point(-1, -1), 1,
                     cv::BORDER_CONSTANT, cv::Scalar(0));
}

cv::Mat drawSilhouetteDebug(const cv::Mat& image, const cv::Mat& raw, const cv::Mat& silhouette)
{
  cv::Mat out;
  if (image.channels() == 1)
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  else
    out = image.clone();
  if (raw.size() != out.size() || silhouette.size() != out.size())
    return out;
  cv::Mat tinted = out.clone();
  tinted.setTo(cv::Scalar(0, 255, 0), silhouette);
  tinted.setTo(cv::Scalar(255, 0, 0), raw == kShadowValue);
  cv::addWeighted(out, 0.55, tinted, 0.45, 0.0, out);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(silhouette.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(out, contours, -1, cv::Scalar(0, 255, 0), 1);
  return out;
}

}  // namespace torso_tracker
