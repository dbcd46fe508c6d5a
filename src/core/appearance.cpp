#include <torso_tracker/appearance.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace torso_tracker
{
namespace
{
constexpr int kShift = 6;  // 256 / 2^6 = Appearance::kLevels levels a channel
static_assert((256 >> kShift) == Appearance::kLevels, "levels and shift disagree");

bool normalise(std::vector<float>& h)
{
  double sum = 0.0;
  for (float v : h)
    sum += v;
  if (sum < Appearance::kMinPixels)
  {
    h.clear();
    return false;
  }
  for (float& v : h)
    v = static_cast<float>(v / sum);
  return true;
}

double bhattacharyya(const std::vector<float>& p, const std::vector<float>& q)
{
  double bc = 0.0;
  for (size_t i = 0; i < p.size(); ++i)
    bc += std::sqrt(static_cast<double>(p[i]) * q[i]);
  return std::sqrt(std::max(0.0, 1.0 - bc));
}
}  // namespace

Appearance measureAppearance(const cv::Mat& colour, const cv::Mat& silhouette, const std::vector<cv::Point>& contour)
{
  Appearance a;
  if (colour.type() != CV_8UC3 || colour.size() != silhouette.size() || silhouette.type() != CV_8UC1 ||
      contour.size() < 3)
    return a;
  const cv::Rect box = cv::boundingRect(contour) & cv::Rect(0, 0, colour.cols, colour.rows);
  if (box.area() <= 0)
    return a;
  cv::Mat inside = cv::Mat::zeros(box.size(), CV_8UC1);
  const std::vector<std::vector<cv::Point>> outline{contour};
  cv::drawContours(inside, outline, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(), 0, -box.tl());
  std::vector<float> upper(Appearance::kBins, 0.f), lower(Appearance::kBins, 0.f);
  const int middle = box.height / 2;
  for (int y = 0; y < box.height; ++y)
  {
    const uchar* in = inside.ptr<uchar>(y);
    const uchar* fg = silhouette.ptr<uchar>(box.y + y) + box.x;
    const cv::Vec3b* px = colour.ptr<cv::Vec3b>(box.y + y) + box.x;
    std::vector<float>& h = y < middle ? upper : lower;
    for (int x = 0; x < box.width; ++x)
      if (in[x] && fg[x])
        h[static_cast<size_t>(((px[x][0] >> kShift) * Appearance::kLevels + (px[x][1] >> kShift)) *
                                  Appearance::kLevels + (px[x][2] >> kShift))] += 1.f;
  }
  if (normalise(upper) && normalise(lower))
  {
    a.upper = std::move(upper);
    a.lower = std::move(lower);
  }
  return a;
}

double appearanceDistance(const Appearance& a, const Appearance& b)
{
  if (!a.valid() || !b.valid())
    return -1.0;
  return 0.5 * (bhattacharyya(a.upper, b.upper) + bhattacharyya(a.lower, b.lower));
}

void learnAppearance(Appearance& model, const Appearance& seen, double rate)
{
  if (!seen.valid())
    return;
  if (!model.valid())
  {
    model = seen;
    return;
  }
  const float r = static_cast<float>(std::min(1.0, std::max(0.0, rate)));
  for (size_t i = 0; i < model.upper.size(); ++i)
  {
    model.upper[i] = (1.f - r) * model.upper[i] + r * seen.upper[i];
    model.lower[i] = (1.f - r) * model.lower[i] + r * seen.lower[i];
  }
}

}  // namespace torso_tracker
