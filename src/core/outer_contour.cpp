#include <torso_tracker/outer_contour.hpp>

#include <algorithm>

namespace torso_tracker
{
namespace
{
// Chain code directions as OpenCV numbers them: 0 right, then counter-clockwise in image coordinates.
const cv::Point kCode[8] = {{1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}};

bool zeroBorder(const cv::Mat& mask)
{
  const auto zero = [](const uint8_t* p, int n) { return std::all_of(p, p + n, [](uint8_t v) { return v == 0; }); };
  if (!zero(mask.ptr<uint8_t>(0), mask.cols) || !zero(mask.ptr<uint8_t>(mask.rows - 1), mask.cols))
    return false;
  for (int y = 1; y < mask.rows - 1; ++y)
    if (mask.ptr<uint8_t>(y)[0] || mask.ptr<uint8_t>(y)[mask.cols - 1])
      return false;
  return true;
}

// Suzuki's outer border following from i0 (the component's first pixel, whose left neighbour is zero), in
// OpenCV's order: the first neighbour clockwise from the left is where the trace returns to; each step searches
// counter-clockwise from the way back; a point is written where the direction changes (CHAIN_APPROX_SIMPLE).
void follow(const uint8_t* i0, int step, cv::Point pt, std::vector<cv::Point>& out)
{
  int delta[16];
  for (int s = 0; s < 16; ++s)
    delta[s] = kCode[s & 7].x + kCode[s & 7].y * step;
  int s = 4;
  const uint8_t* i1;
  do
  {
    s = (s - 1) & 7;
    i1 = i0 + delta[s];
  } while (*i1 == 0 && s != 4);
  if (s == 4)
  {
    out.push_back(pt);  // a single pixel
    return;
  }
  const uint8_t *i3 = i0, *i4 = i0;
  int prev_s = s ^ 4;
  for (;;)
  {
    while (s < 15)
    {
      i4 = i3 + delta[++s];
      if (*i4)
        break;
    }
    s &= 7;
    if (s != prev_s)
    {
      out.push_back(pt);
      prev_s = s;
    }
    pt += kCode[s];
    if (i4 == i0 && i3 == i1)
      return;
    i3 = i4;
    s = (s + 4) & 7;
  }
}
}  // namespace

bool outerContour(const cv::Mat& mask, std::vector<cv::Point>& out)
{
  CV_Assert(mask.type() == CV_8UC1);
  out.clear();
  if (mask.rows < 3 || mask.cols < 3 || !zeroBorder(mask))
    return false;
  for (int y = 1; y < mask.rows - 1; ++y)
  {
    const uint8_t* row = mask.ptr<uint8_t>(y);
    const uint8_t* first = std::find_if(row, row + mask.cols, [](uint8_t v) { return v != 0; });
    if (first != row + mask.cols)
    {
      follow(first, static_cast<int>(mask.step), cv::Point(static_cast<int>(first - row), y), out);
      return true;
    }
  }
  return false;
}
}  // namespace torso_tracker
