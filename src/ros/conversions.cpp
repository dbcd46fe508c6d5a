#include <torso_tracker/ros/conversions.hpp>

#include <torso_tracker/pixel_box.hpp>

#include <algorithm>
#include <cmath>

namespace torso_tracker
{

sensor_msgs::RegionOfInterest toRoi(const cv::Rect2f& box, int image_width, int image_height)
{
  sensor_msgs::RegionOfInterest roi;  // all zeros = no box
  const cv::Rect pixels = pixelBox(box, cv::Size(image_width, image_height));
  if (pixels.empty())
    return roi;
  roi.x_offset = static_cast<uint32_t>(pixels.x);
  roi.y_offset = static_cast<uint32_t>(pixels.y);
  roi.width = static_cast<uint32_t>(pixels.width);
  roi.height = static_cast<uint32_t>(pixels.height);
  roi.do_rectify = false;
  return roi;
}

sensor_msgs::RegionOfInterest pixelRectToRoi(const cv::Rect2f& rect, int image_width, int image_height)
{
  sensor_msgs::RegionOfInterest roi;  // all zeros = no box
  if (!std::isfinite(rect.x) || !std::isfinite(rect.y) || !std::isfinite(rect.width) || !std::isfinite(rect.height) ||
      !(rect.width > 0.f) || !(rect.height > 0.f) || image_width <= 0 || image_height <= 0)
    return roi;
  const double x0 = std::max(0.0, std::floor(static_cast<double>(rect.x)));
  const double y0 = std::max(0.0, std::floor(static_cast<double>(rect.y)));
  const double x1 = std::min(static_cast<double>(image_width), std::ceil(static_cast<double>(rect.x) + rect.width));
  const double y1 = std::min(static_cast<double>(image_height), std::ceil(static_cast<double>(rect.y) + rect.height));
  if (!(x1 > x0) || !(y1 > y0))
    return roi;
  roi.x_offset = static_cast<uint32_t>(x0);
  roi.y_offset = static_cast<uint32_t>(y0);
  roi.width = static_cast<uint32_t>(x1 - x0);
  roi.height = static_cast<uint32_t>(y1 - y0);
  roi.do_rectify = false;
  return roi;
}

cv::Rect2f fromRoi(const sensor_msgs::RegionOfInterest& roi)
{
  return cv::Rect2f(static_cast<float>(roi.x_offset), static_cast<float>(roi.y_offset), static_cast<float>(roi.width),
                    static_cast<float>(roi.height));
}

geometry_msgs::Polygon toPolygon(const std::vector<cv::Point2f>& outline)
{
  geometry_msgs::Polygon polygon;
  polygon.points.reserve(outline.size());
  for (const cv::Point2f& p : outline)
  {
    geometry_msgs::Point32 q;
    q.x = p.x;
    q.y = p.y;
    q.z = 0.f;
    polygon.points.push_back(q);
  }
  return polygon;
}

std::vector<cv::Point2f> fromPolygon(const geometry_msgs::Polygon& polygon)
{
  std::vector<cv::Point2f> outline;
  outline.reserve(polygon.points.size());
  for (const geometry_msgs::Point32& q : polygon.points)
    outline.emplace_back(q.x, q.y);
  return outline;
}

SegmentMsg toMsg(const Segment& segment)
{
  SegmentMsg msg;
  msg.polygon = toPolygon(segment.outline);
  msg.area = static_cast<float>(segment.area);
  msg.label = segment.label;
  return msg;
}

Segment fromMsg(const SegmentMsg& msg)
{
  Segment segment;
  segment.outline = fromPolygon(msg.polygon);
  segment.area = msg.area;
  segment.label = msg.label;
  return segment;
}

namespace
{
// TorsoStamped and TrackedTorso share these fields.
template <typename Msg>
void fillTorso(const Segmentation& segmentation, const TorsoEstimate& torso, int image_width, int image_height, Msg* msg)
{
  msg->confidence = 0.f;
  msg->torso_segment = -1;
  const std::vector<Segment>& segments = segmentation.segments;
  msg->segments.reserve(segments.size());
  for (const Segment& segment : segments)
    msg->segments.push_back(toMsg(segment));
  if (!torso.valid)
    return;
  msg->box = toRoi(torso.box, image_width, image_height);
  if (msg->box.width > 0 && msg->box.height > 0)
  {
    const float confidence = torso.confidence;
    msg->confidence = std::isfinite(confidence) ? std::min(1.f, std::max(0.f, confidence)) : 0.f;
  }
  if (torso.segment_index >= 0 && torso.segment_index < static_cast<int>(segments.size()))
    msg->torso_segment = torso.segment_index;
}
}  // namespace

TorsoStamped toMsg(const FrameResult& result, const std_msgs::Header& header, int image_width, int image_height)
{
  TorsoStamped msg;
  msg.header = header;
  msg.confidence = 0.f;
  msg.torso_segment = -1;
  if (result.ok)
    fillTorso(result.segmentation, result.torso, image_width, image_height, &msg);
  return msg;
}

TrackedTorso toMsg(const FigureResult& figure, int image_width, int image_height)
{
  TrackedTorso msg;
  msg.track_id = figure.track_id;
  msg.state = toString(figure.state);
  msg.figure_box = pixelRectToRoi(figure.figure_box, image_width, image_height);  // cv::boundingRect: counts pixels
  msg.age = static_cast<uint32_t>(std::max(0, figure.age));
  msg.missed = static_cast<uint32_t>(std::max(0, figure.missed));
  fillTorso(figure.segmentation, figure.torso, image_width, image_height, &msg);
  return msg;
}

TorsoArray toArrayMsg(const FrameResult& result, const std_msgs::Header& header, int image_width, int image_height)
{
  TorsoArray msg;
  msg.header = header;
  msg.primary = -1;
  if (!result.ok)
    return msg;
  for (size_t i = 0; i < result.figures.size(); ++i)
  {
    const FigureResult& figure = result.figures[i];
    const bool primary = static_cast<int>(i) == result.primary;
    if (!figure.published && !primary)
      continue;  // a blob seen once or twice is noise until it persists (unless publish_unconfirmed)
    if (primary)
      msg.primary = static_cast<int32_t>(msg.torsos.size());
    msg.torsos.push_back(toMsg(figure, image_width, image_height));
  }
  return msg;
}

}  // namespace torso_tracker
