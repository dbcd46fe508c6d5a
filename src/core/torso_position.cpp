// The torso in 3-D: robust depth of the torso segment, pinhole back-projection of its box centre.
#include <torso_tracker/torso_position.hpp>

#include <torso_tracker/depth_silhouette.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace torso_tracker
{

cv::Point3d deprojectPixel(const cv::Point2d& pixel, double z, const PinholeIntrinsics& k)
{
  return cv::Point3d((pixel.x - k.cx) * z / k.fx, (pixel.y - k.cy) * z / k.fy, z);
}

namespace
{
// The valid depths [m] of the pixels of `roi` where `mask` is non-zero.
std::vector<float> maskedDepths(const cv::Mat& depth, const cv::Mat& mask, const cv::Rect& roi)
{
  std::vector<float> values;
  values.reserve(static_cast<size_t>(roi.area()));
  for (int r = roi.y; r < roi.y + roi.height; ++r)
  {
    const uint8_t* m = mask.ptr<uint8_t>(r);
    for (int c = roi.x; c < roi.x + roi.width; ++c)
    {
      const float z = m[c] ? depthMetres(depth, r, c) : 0.0f;
      if (z > 0.0f)
        values.push_back(z);
    }
  }
  return values;
}

float medianOf(std::vector<float>& values)
{
  const auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The mean pixel (centre of the pixel) of the box's foreground pixels within [near, far] m; false if none.
bool meanPixel(const cv::Mat& depth, const cv::Mat& silhouette, const cv::Rect& roi, float near, float far,
               cv::Point2d* mean)
{
  double su = 0.0, sv = 0.0;
  long n = 0;
  for (int r = roi.y; r < roi.y + roi.height; ++r)
  {
    const uint8_t* m = silhouette.empty() ? nullptr : silhouette.ptr<uint8_t>(r);
    for (int c = roi.x; c < roi.x + roi.width; ++c)
    {
      if (m && !m[c])
        continue;
      const float z = depthMetres(depth, r, c);
      if (z >= near && z <= far)
      {
        su += c + 0.5;
        sv += r + 0.5;
        ++n;
      }
    }
  }
  if (n == 0)
    return false;
  *mean = cv::Point2d(su / n, sv / n);
  return true;
}

// The torso segment's pixels inside roi (the whole roi without a polygon), and the silhouette's.
cv::Mat segmentMask(const cv::Mat& silhouette, const std::vector<cv::Point2f>& polygon, const cv::Rect& roi,
                    const cv::Size& size)
{
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  cv::Mat view = mask(roi);
  if (polygon.size() >= 3)
  {
    std::vector<cv::Point> pts;  // 1/16 px precision, relative to the box
    pts.reserve(polygon.size());
    for (const cv::Point2f& p : polygon)
      pts.emplace_back(cvRound((p.x - roi.x) * 16.0f), cvRound((p.y - roi.y) * 16.0f));
    cv::fillPoly(view, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8, 4);
  }
  else
    view.setTo(255);
  if (!silhouette.empty())
    cv::bitwise_and(view, silhouette(roi), view);
  return mask;
}
}  // namespace

double medianDepth(const cv::Mat& depth, const cv::Mat& mask, const cv::Rect& roi)
{
  if (depth.empty() || mask.size() != depth.size() || mask.type() != CV_8UC1 ||
      (depth.type() != CV_16UC1 && depth.type() != CV_32FC1))
    return 0.0;
  std::vector<float> values = maskedDepths(depth, mask, roi & cv::Rect(0, 0, depth.cols, depth.rows));
  return values.empty() ? 0.0 : medianOf(values);
}

double frontDepth(std::vector<float>& values, double band)
{
  if (values.empty())
    return 0.0;
  const auto q20 = values.begin() + static_cast<long>(values.size() / 5);
  std::nth_element(values.begin(), q20, values.end());
  const float far = *q20 + static_cast<float>(band);
  const auto end = std::partition(values.begin(), values.end(), [far](float z) { return z <= far; });
  std::vector<float> front(values.begin(), end);
  return medianOf(front);
}

double densestDepth(std::vector<float>& values, double width)
{
  if (values.empty())
    return 0.0;
  std::sort(values.begin(), values.end());
  const float w = static_cast<float>(width);
  size_t best_first = 0, best_count = 0, last = 0;
  for (size_t first = 0; first < values.size(); ++first)
  {
    last = std::max(last, first);
    while (last + 1 < values.size() && values[last + 1] <= values[first] + w)
      ++last;
    if (last - first + 1 > best_count)
    {
      best_count = last - first + 1;
      best_first = first;
    }
  }
  return values[best_first + best_count / 2];
}

TorsoPosition torsoPosition(const cv::Mat& depth, const cv::Mat& silhouette, const std::vector<cv::Point2f>& polygon,
                            const cv::Rect& box, const PinholeIntrinsics& k, const TorsoPositionParams& params)
{
  TorsoPosition out;
  if (depth.empty() || (depth.type() != CV_16UC1 && depth.type() != CV_32FC1) || box.area() <= 0 ||
      !(k.fx > 0) || !(k.fy > 0) ||
      (!silhouette.empty() && (silhouette.size() != depth.size() || silhouette.type() != CV_8UC1)))
    return out;
  const cv::Rect roi = box & cv::Rect(0, 0, depth.cols, depth.rows);
  if (roi.area() <= 0)
    return out;
  std::vector<float> values = maskedDepths(depth, segmentMask(silhouette, polygon, roi, depth.size()), roi);
  double surface = 0.0;
  if (params.cluster_width > 0.0 && !values.empty())
  {
    // The densest window among the samples within 2 depth_band of the front (the background is farther).
    const auto q20 = values.begin() + static_cast<long>(values.size() / 5);
    std::nth_element(values.begin(), q20, values.end());
    const float reach = *q20 + 2.0f * static_cast<float>(params.depth_band);
    values.erase(std::partition(values.begin(), values.end(), [reach](float z) { return z <= reach; }), values.end());
    surface = densestDepth(values, params.cluster_width);
  }
  else
    surface = frontDepth(values, params.depth_band);
  if (surface <= 0.0)
    return out;
  const double box_row = box.y + params.centre_row * box.height;
  cv::Point2d pixel(box.x + box.width / 2.0, box_row);
  cv::Point2d mean;
  const float band = static_cast<float>(params.depth_band);
  if (meanPixel(depth, silhouette, roi, static_cast<float>(surface) - band, static_cast<float>(surface) + band, &mean))
    pixel = cv::Point2d(mean.x, (1.0 - params.centroid_weight) * box_row + params.centroid_weight * mean.y);
  const double z = surface + params.surface_to_centre;
  out.valid = true;
  out.centre = deprojectPixel(pixel, z, k);
  out.width = box.width * z / k.fx;
  out.height = box.height * z / k.fy;
  return out;
}

}  // namespace torso_tracker
