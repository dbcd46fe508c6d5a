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

double medianDepth(const cv::Mat& depth, const cv::Mat& mask, const cv::Rect& roi)
{
  if (depth.empty() || mask.size() != depth.size() || mask.type() != CV_8UC1 ||
      (depth.type() != CV_16UC1 && depth.type() != CV_32FC1))
    return 0.0;
  const cv::Rect box = roi & cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<float> values;
  values.reserve(static_cast<size_t>(box.area()));
  for (int r = box.y; r < box.y + box.height; ++r)
  {
    const uint8_t* m = mask.ptr<uint8_t>(r);
    for (int c = box.x; c < box.x + box.width; ++c)
    {
      if (!m[c])
        continue;
      const float z = depthMetres(depth, r, c);
      if (z > 0.0f)
        values.push_back(z);
    }
  }
  if (values.empty())
    return 0.0;
  const auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

TorsoPosition torsoPosition(const cv::Mat& depth, const cv::Mat& silhouette, const std::vector<cv::Point2f>& polygon,
                            const cv::Rect& box, const PinholeIntrinsics& k, double surface_to_centre,
                            double centre_row)
{
  TorsoPosition out;
  if (depth.empty() || box.area() <= 0 || !(k.fx > 0) || !(k.fy > 0) ||
      (!silhouette.empty() && (silhouette.size() != depth.size() || silhouette.type() != CV_8UC1)))
    return out;
  const cv::Rect roi = box & cv::Rect(0, 0, depth.cols, depth.rows);
  if (roi.area() <= 0)
    return out;
  cv::Mat mask = cv::Mat::zeros(depth.size(), CV_8UC1);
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
  const double surface = medianDepth(depth, mask, roi);
  if (surface <= 0.0)
    return out;
  const double z = surface + surface_to_centre;
  out.valid = true;
  out.centre = deprojectPixel(cv::Point2d(box.x + box.width / 2.0, box.y + centre_row * box.height), z, k);
  out.width = box.width * z / k.fx;
  out.height = box.height * z / k.fy;
  return out;
}

}  // namespace torso_tracker
