#include <torso_tracker/debug_drawing.hpp>

#include <opencv2/imgproc.hpp>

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

void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& color, double size = 0.4)
{
  cv::putText(img, text, at + cv::Point(1, 1), cv::FONT_HERSHEY_SIMPLEX, size, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, size, color, 1, cv::LINE_AA);
}

void drawSegments(cv::Mat& img, double s, const Segmentation& segmentation)
{
  const auto& segs = segmentation.segments;
  // Segment fills blended over the figure's box only (the rest of the frame is untouched): the debug image
  // must stay cheap. Outlines carry the anti-aliasing.
  const cv::Rect fig = scaledRect(cv::Rect2f(segmentation.figure_box), s) & cv::Rect(0, 0, img.cols, img.rows);
  if (fig.area() > 0 && !segs.empty())
  {
    cv::Mat roi = img(fig);
    cv::Mat overlay = roi.clone();
    for (size_t i = 0; i < segs.size(); ++i)
    {
      if (segs[i].outline.size() < 3)
        continue;
      const std::vector<std::vector<cv::Point>> poly{scaled(segs[i].outline, s)};
      cv::fillPoly(overlay, poly, segmentColour(segs[i], i), cv::LINE_8, 0, -fig.tl());
    }
    cv::addWeighted(overlay, 0.45, roi, 0.55, 0.0, roi);
  }
  for (size_t i = 0; i < segs.size(); ++i)
    if (segs[i].outline.size() >= 3)
      cv::polylines(img, std::vector<std::vector<cv::Point>>{scaled(segs[i].outline, s)}, true, segmentColour(segs[i], i), 1,
                    cv::LINE_AA);
  for (const auto& c : segmentation.contours)
    cv::polylines(img, std::vector<std::vector<cv::Point>>{scaled(c, s)}, true, cv::Scalar(255, 255, 255), 1,
                  cv::LINE_AA);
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
    cv::circle(img, v, 2, cv::Scalar(0, 255, 255), cv::FILLED, cv::LINE_AA);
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
}  // namespace

cv::Mat drawDebugImage(const cv::Mat& silhouette, const FrameResult& result)
{
  if (silhouette.empty())
    return cv::Mat();
  // Scale small images up so text stays readable (x2 at 320x240).
  const double s = silhouette.cols <= 320 ? 2.0 : (silhouette.cols < 640 ? 640.0 / silhouette.cols : 1.0);
  cv::Mat grey;
  if (silhouette.type() == CV_8UC1)
    grey = silhouette;
  else
    grey = cv::Mat::zeros(silhouette.size(), CV_8UC1);
  cv::Mat small;
  cv::cvtColor(grey / 3, small, cv::COLOR_GRAY2BGR);  // dim silhouette as the backdrop
  cv::Mat img;
  cv::resize(small, img, cv::Size(), s, s, cv::INTER_NEAREST);

  if (result.figures.empty())
  {
    drawSegments(img, s, result.segmentation);
    drawMatching(img, s, result.torso);
    drawTorso(img, s, result.torso, "torso", false);
  }
  for (const Segmentation& blob : result.merged)
    drawSegments(img, s, blob);
  for (size_t i = 0; i < result.figures.size(); ++i)
  {
    const FigureResult& f = result.figures[i];
    const bool primary = static_cast<int>(i) == result.primary;
    if (!f.confirmed && !primary)
      continue;  // not published either
    drawSegments(img, s, f.segmentation);
    if (primary)
      drawMatching(img, s, f.torso);
    // Several people: every box is named by its track; a predicted one is dashed.
    const std::string name = "#" + std::to_string(f.track_id) + (primary ? " torso" : "") +
                             (f.state == TrackState::Tracked ? "" : std::string(" ") + toString(f.state));
    // Overlapping people have overlapping boxes: every other name goes below its box.
    drawTorso(img, s, f.torso, name, f.state != TrackState::Tracked, i % 2 == 1);
  }
  const TorsoEstimate& t = result.torso;

  // Legend.
  const int y0 = img.rows - 44;
  cv::rectangle(img, cv::Rect(4, y0 - 12, 230, 52), cv::Scalar(30, 30, 30), cv::FILLED);
  label(img, result.ok ? (t.valid ? "#track torso box (conf. source)" : "no torso") : ("refused: " + result.error),
        cv::Point(10, y0), t.valid ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 140, 255));
  label(img, "white: contour", cv::Point(10, y0 + 14), cv::Scalar(255, 255, 255));
  int x = 110;
  for (const char* part : {"torso", "head", "arm", "leg"})
  {
    Segment probe;
    probe.label = part;
    label(img, part, cv::Point(x, y0 + 14), segmentColour(probe, 0));
    x += 8 * static_cast<int>(std::strlen(part)) + 10;
  }
  label(img, "dashed: search / predicted box  dots: vertices", cv::Point(10, y0 + 28), cv::Scalar(0, 200, 255));
  return img;
}

}  // namespace torso_tracker
