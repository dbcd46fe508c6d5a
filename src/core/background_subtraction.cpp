#include <torso_tracker/background_subtraction.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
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
                       params.remove_shadows != params_.remove_shadows;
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

void BackgroundSubtraction::apply(const cv::Mat& image, cv::Mat& silhouette, cv::Mat* raw)
{
  if (image.empty())
    throw std::invalid_argument("BackgroundSubtraction: empty image");
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    throw std::invalid_argument("BackgroundSubtraction: image type must be CV_8UC3 or CV_8UC1");
  if (image.size() != size_ || image.type() != type_)
  {
    if (frames_seen_ > 0)
      build();
    size_ = image.size();
    type_ = image.type();
  }
  model_->apply(image, raw_, params_.learning_rate);
  ++frames_seen_;
  // Shadows (127) and background (0) both become 0.
  cv::threshold(raw_, silhouette, kShadowValue, 255, cv::THRESH_BINARY);
  morph(silhouette, cv::MORPH_OPEN, params_.open_size);
  morph(silhouette, cv::MORPH_CLOSE, params_.close_size);
  if (raw)
    raw_.copyTo(*raw);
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
