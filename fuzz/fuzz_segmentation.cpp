// libFuzzer harness: random point sets (duplicates, collinear runs, huge coordinates, NaN) through the
// reconstruction and the flow segmentation.
#include <torso_tracker/curve_reconstruction.hpp>
#include <torso_tracker/flow_segmentation.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  if (size < 2)
    return 0;
  const uint8_t mode = data[0];
  data += 1;
  size -= 1;
  std::vector<std::vector<cv::Point2f>> curves(1);
  std::vector<cv::Point2f> all;
  while (size >= 2)
  {
    cv::Point2f p;
    if (mode & 1)
    {
      // Raw floats: anything goes, NaN and 1e38 included.
      if (size < 8)
        break;
      std::memcpy(&p.x, data, 4);
      std::memcpy(&p.y, data + 4, 4);
      data += 8;
      size -= 8;
    }
    else
    {
      // Small grid coordinates: many duplicates and collinear runs.
      p = cv::Point2f(static_cast<float>(data[0] % 32), static_cast<float>(data[1] % 32));
      data += 2;
      size -= 2;
    }
    if ((mode & 2) && p.x == 0.f && !curves.back().empty())
      curves.emplace_back();  // start another curve
    curves.back().push_back(p);
    all.push_back(p);
  }
  torso_tracker::SegmentationParams params;
  params.num_segments = 1 + mode % 7;
  params.merge_rule = (mode & 4) ? torso_tracker::MergeRule::Persistence : torso_tracker::MergeRule::BallDistance;
  const auto seg = torso_tracker::segmentCurves(curves, params);
  for (size_t i = 1; i < seg.segments.size(); ++i)
    if (seg.segments[i - 1].area < seg.segments[i].area)
      std::abort();  // sorted by area, largest first
  double sum = 0.0;
  for (const auto& s : seg.segments)
    sum += s.area;
  if (std::abs(sum - seg.figure_area) > 1e-6 * std::max(1.0, seg.figure_area))
    std::abort();  // the segments partition the inside triangles
  (void)torso_tracker::reconstructCurves(all);
  (void)torso_tracker::countNonDelaunayEdges(all);
  return 0;
}
