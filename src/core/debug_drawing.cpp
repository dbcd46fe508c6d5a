#include <torso_tracker/debug_drawing.hpp>
#include <torso_tracker/preprocessing.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace torso_tracker
{
namespace
{
const cv::Scalar kPalette[] = {{60, 180, 255}, {255, 160, 60}, {90, 220, 90}, {220, 90, 220},
                               {80, 80, 240},  {240, 230, 80}, {160, 120, 60}, {200, 200, 200}};

// Labelled segments get their part's colour (the same in every frame); unlabelled ones a palette colour.
cv::Scalar segmentColour(const Segment& s, size_t index)
{
  if (s.label == "torso")
    return cv::Scalar(60, 180, 255);
  if (s.label == "head")
    return cv::Scalar(220, 90, 220);
  if (s.label == "arm")
    return cv::Scalar(255, 160, 60);
  if (s.label == "leg")
    return cv::Scalar(90, 220, 90);
  return kPalette[(index + 4) % 8];
}

std::vector<cv::Point> scaled(const std::vector<cv::Point2f>& pts, double s)
{
  std::vector<cv::Point> out;
  out.reserve(pts.size());
  for (const auto& p : pts)
    out.emplace_back(cvRound((p.x + 0.5) * s - 0.5), cvRound((p.y + 0.5) * s - 0.5));
  return out;
}

cv::Rect scaledRect(const cv::Rect2f& r, double s)
{
  return cv::Rect(cvRound(r.x * s), cvRound(r.y * s), cvRound(r.width * s), cvRound(r.height * s));
}

void dashedRect(cv::Mat& img, const cv::Rect& r, const cv::Scalar& color)
{
  const cv::Point c[4] = {r.tl(), {r.x + r.width, r.y}, r.br(), {r.x, r.y + r.height}};
  for (int k = 0; k < 4; ++k)
  {
    const cv::Point a = c[k], b = c[(k + 1) % 4];
    const double len = cv::norm(b - a);
    for (double t = 0; t < len; t += 8.0)
    {
      const cv::Point2d d = cv::Point2d(b - a) / std::max(len, 1.0);
      cv::line(img, a + cv::Point(d * t), a + cv::Point(d * std::min(t + 4.0, len)), color, 1);
    }
  }
}

// LINE_8 with a 1-px shadow: anti-aliased Hershey text costs ~80 us a label, this ~5 us.
void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& color, double size = 0.4,
           int line_type = cv::LINE_8)
{
  cv::putText(img, text, at + cv::Point(1, 1), cv::FONT_HERSHEY_SIMPLEX, size, cv::Scalar(0, 0, 0),
              line_type == cv::LINE_AA ? 2 : 1, line_type);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, size, color, 1, line_type);
}

// Segment fills blended over the figure's box only, at the silhouette's own scale (a quarter of the pixels
// at 320x240; the image is scaled up after): one label pass, then one blend of the labelled pixels.
// Returns the box it drew in.
cv::Rect fillSegments(cv::Mat& small, cv::Mat& labels, const Segmentation& segmentation)
{
  const auto& segs = segmentation.segments;
  const cv::Rect fig = segmentation.figure_box & cv::Rect(0, 0, small.cols, small.rows);
  if (fig.area() <= 0 || segs.empty())
    return cv::Rect();
  labels.create(fig.size(), CV_8UC1);
  labels.setTo(0);
  std::vector<cv::Scalar> colours(1);
  for (size_t i = 0; i < segs.size() && i < 255; ++i)
  {
    colours.push_back(segmentColour(segs[i], i));
    if (segs[i].outline.size() < 3)
      continue;
    const std::vector<std::vector<cv::Point>> poly{scaled(segs[i].outline, 1.0)};
    cv::fillPoly(labels, poly, cv::Scalar(static_cast<double>(i + 1)), cv::LINE_8, 0, -fig.tl());
  }
  for (int y = 0; y < fig.height; ++y)
  {
    const uchar* l = labels.ptr<uchar>(y);
    cv::Vec3b* px = small.ptr<cv::Vec3b>(fig.y + y) + fig.x;
    for (int x = 0; x < fig.width; ++x)
      if (l[x])
        for (int c = 0; c < 3; ++c)
          px[x][c] = cv::saturate_cast<uchar>(0.45f * static_cast<float>(colours[l[x]][c]) + 0.55f * px[x][c]);
  }
  return fig;
}

// Outlines, contours and names, at the image's scale (anti-aliased).
void drawSegments(cv::Mat& img, double s, const Segmentation& segmentation)
{
  const auto& segs = segmentation.segments;
  for (size_t i = 0; i < segs.size(); ++i)
    if (segs[i].outline.size() >= 3)
      cv::polylines(img, std::vector<std::vector<cv::Point>>{scaled(segs[i].outline, s)}, true, segmentColour(segs[i], i), 1,
                    cv::LINE_8);
  for (const auto& c : segmentation.contours)
    cv::polylines(img, std::vector<std::vector<cv::Point>>{scaled(c, s)}, true, cv::Scalar(255, 255, 255), 1,
                  cv::LINE_8);
  for (size_t i = 0; i < segs.size(); ++i)
  {
    char text[64];
    std::snprintf(text, sizeof(text), "%zu%s %.0f", i, segs[i].label.empty() ? "" : (" " + segs[i].label).c_str(),
                  segs[i].area);
    label(img, text, cv::Point(cvRound(segs[i].centroid.x * s) - 10, cvRound(segs[i].centroid.y * s)),
          segmentColour(segs[i], i), 0.35);
  }
}

// The matcher's search window and the torso vertices it matched.
void drawMatching(cv::Mat& img, double s, const TorsoEstimate& t)
{
  if (t.search_window.area() > 0)
    dashedRect(img, scaledRect(cv::Rect2f(t.search_window), s), cv::Scalar(0, 200, 255));
  for (const auto& v : scaled(t.vertices, s))
    cv::circle(img, v, 2, cv::Scalar(0, 255, 255), cv::FILLED, cv::LINE_8);
}

void drawTorso(cv::Mat& img, double s, const TorsoEstimate& t, const std::string& name, bool predicted,
               bool text_below = false)
{
  if (!t.valid)
    return;
  const cv::Rect box = scaledRect(t.box, s);
  const cv::Scalar color = t.confidence >= 0.5 ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 140, 255);
  if (predicted)
    dashedRect(img, box, color);
  else
    cv::rectangle(img, box, color, 2);
  char text[96];
  // The calibrated probability, then the thesis's area confidence (issue 14).
  std::snprintf(text, sizeof(text), "%s p%.2f a%.2f %s", name.c_str(), t.confidence, t.area_confidence,
                t.source.c_str());
  label(img, text, text_below ? cv::Point(box.x, std::min(box.br().y + 14, img.rows - 4)) : cv::Point(box.x, std::max(box.y - 4, 12)),
        color, 0.45);
}
// The dim silhouette (a third of its grey) as the backdrop, at its own size; black outside its non-zero box.
// Returns the box it drew in.
cv::Rect backdrop(const cv::Mat& silhouette, cv::Mat& small)
{
  small.create(silhouette.size(), CV_8UC3);
  small.setTo(cv::Scalar::all(0));
  if (silhouette.type() != CV_8UC1)
    return cv::Rect();
  const cv::Rect nz = nonZeroBounds(silhouette);  // = cv::boundingRect
  for (int y = nz.y; y < nz.y + nz.height; ++y)
  {
    const uchar* g = silhouette.ptr<uchar>(y);
    cv::Vec3b* px = small.ptr<cv::Vec3b>(y);
    for (int x = nz.x; x < nz.x + nz.width; ++x)
      if (g[x])
      {
        const uchar v = static_cast<uchar>((g[x] + 1) / 3);  // = cvRound(g / 3.0), as grey / 3 gave
        px[x] = cv::Vec3b(v, v, v);
      }
  }
  return nz;
}

// Nearest-neighbour upscale of `dirty` (the rest of `small` is black) into the cleared `img`; as cv::resize's
// INTER_NEAREST (source pixel floor(x * src / dst)), ~6x cheaper than it on the whole image at 320x240.
void upscale(const cv::Mat& small, const cv::Rect& dirty, cv::Mat& img, std::vector<int>& xs)
{
  img.setTo(cv::Scalar::all(0));
  if (dirty.area() <= 0)
    return;
  const double fx = static_cast<double>(small.cols) / img.cols, fy = static_cast<double>(small.rows) / img.rows;
  const cv::Rect out = cv::Rect(cvFloor(dirty.x / fx), cvFloor(dirty.y / fy), cvCeil(dirty.width / fx) + 2,
                                cvCeil(dirty.height / fy) + 2) &
                       cv::Rect(0, 0, img.cols, img.rows);
  xs.resize(static_cast<size_t>(out.width));
  for (int x = 0; x < out.width; ++x)
    xs[x] = std::min(cvFloor((out.x + x) * fx), small.cols - 1);
  int last = -1;
  for (int y = out.y; y < out.y + out.height; ++y)
  {
    const int sy = std::min(cvFloor(y * fy), small.rows - 1);
    cv::Vec3b* d = img.ptr<cv::Vec3b>(y) + out.x;
    if (sy == last)
    {
      std::memcpy(img.ptr<uchar>(y) + 3 * out.x, img.ptr<uchar>(y - 1) + 3 * out.x, 3 * static_cast<size_t>(out.width));
      continue;
    }
    const cv::Vec3b* src = small.ptr<cv::Vec3b>(sy);
    for (int x = 0; x < out.width; ++x)
      d[x] = src[xs[x]];
    last = sy;
  }
}

const char* kLegendLines[] = {"white: contour", "dashed: search / predicted box  dots: vertices"};

// The legend (a box of text that only changes with the first line) rendered once into `legend`.
void renderLegend(cv::Mat& legend, const std::string& first, const cv::Scalar& colour)
{
  int width = 230;
  for (const std::string& line : {first, std::string(kLegendLines[1])})
    width = std::max(width, cv::getTextSize(line, cv::FONT_HERSHEY_SIMPLEX, 0.4, 2, nullptr).width + 14);
  legend.create(52, width, CV_8UC3);
  legend.setTo(cv::Scalar(30, 30, 30));
  // Drawn at the positions of the full image relative to the box's top-left (4, y0 - 12).
  const cv::Point o(-4, 12);
  label(legend, first, cv::Point(10, 0) + o, colour, 0.4, cv::LINE_AA);
  label(legend, kLegendLines[0], cv::Point(10, 14) + o, cv::Scalar(255, 255, 255), 0.4, cv::LINE_AA);
  int x = 110;
  for (const char* part : {"torso", "head", "arm", "leg"})
  {
    Segment probe;
    probe.label = part;
    label(legend, part, cv::Point(x, 14) + o, segmentColour(probe, 0), 0.4, cv::LINE_AA);
    x += 8 * static_cast<int>(std::strlen(part)) + 10;
  }
  label(legend, kLegendLines[1], cv::Point(10, 28) + o, cv::Scalar(0, 200, 255), 0.4, cv::LINE_AA);
}

std::vector<const Segmentation*> drawnSegmentations(const FrameResult& result)
{
  std::vector<const Segmentation*> out;
  if (result.figures.empty())
    out.push_back(&result.segmentation);
  for (const Segmentation& blob : result.merged)
    out.push_back(&blob);
  for (size_t i = 0; i < result.figures.size(); ++i)
    if (result.figures[i].confirmed || static_cast<int>(i) == result.primary)
      out.push_back(&result.figures[i].segmentation);
  return out;
}
}  // namespace

const cv::Mat& DebugDrawer::draw(const cv::Mat& silhouette, const FrameResult& result)
{
  if (silhouette.empty())
  {
    img_ = cv::Mat();
    return img_;
  }
  // Scale small images up so text stays readable (x2 at 320x240).
  const double s = silhouette.cols <= 320 ? 2.0 : (silhouette.cols < 640 ? 640.0 / silhouette.cols : 1.0);
  cv::Rect dirty = backdrop(silhouette, small_);
  const std::vector<const Segmentation*> drawn = drawnSegmentations(result);
  for (const Segmentation* seg : drawn)
    dirty |= fillSegments(small_, labels_, *seg);
  if (img_.u && img_.u->refcount > 1)
    img_ = cv::Mat();  // the caller still holds the last image: do not draw over it
  img_.create(cvRound(silhouette.rows * s), cvRound(silhouette.cols * s), CV_8UC3);
  upscale(small_, dirty, img_, columns_);
  for (const Segmentation* seg : drawn)
    drawSegments(img_, s, *seg);

  if (result.figures.empty())
  {
    drawMatching(img_, s, result.torso);
    drawTorso(img_, s, result.torso, "torso", false);
  }
  for (size_t i = 0; i < result.figures.size(); ++i)
  {
    const FigureResult& f = result.figures[i];
    const bool primary = static_cast<int>(i) == result.primary;
    if (!f.confirmed && !primary)
      continue;  // not published either
    if (primary)
      drawMatching(img_, s, f.torso);
    // Several people: every box is named by its track; a predicted one is dashed.
    const std::string name = "#" + std::to_string(f.track_id) + (primary ? " torso" : "") +
                             (f.state == TrackState::Tracked ? "" : std::string(" ") + toString(f.state));
    // Overlapping people have overlapping boxes: every other name goes below its box.
    drawTorso(img_, s, f.torso, name, f.state != TrackState::Tracked, i % 2 == 1);
  }

  const TorsoEstimate& t = result.torso;
  const std::string first =
      result.ok ? (t.valid ? "#track torso box (conf. source)" : "no torso") : ("refused: " + result.error);
  if (legend_.empty() || first != legend_key_)
  {
    renderLegend(legend_, first, t.valid ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 140, 255));
    legend_key_ = first;
  }
  const cv::Rect at(4, img_.rows - 56, legend_.cols, legend_.rows);
  const cv::Rect visible = at & cv::Rect(0, 0, img_.cols, img_.rows);
  if (visible.area() > 0)
    legend_(visible - at.tl()).copyTo(img_(visible));
  return img_;
}

cv::Mat drawDebugImage(const cv::Mat& silhouette, const FrameResult& result)
{
  DebugDrawer drawer;
  return drawer.draw(silhouette, result);
}

}  // namespace torso_tracker
