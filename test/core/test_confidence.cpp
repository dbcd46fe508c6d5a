// The calibrated confidence (issue 14): the logistic model, the model file, the features, and what a
// non-person figure (a blob, a bar) gets.
#include "shapes.hpp"

#include <torso_tracker/confidence.hpp>
#include <torso_tracker/pipeline.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <fstream>
#include <sstream>

using namespace torso_tracker;

namespace
{
std::string modelText(const std::vector<double>& mean, const std::vector<double>& scale,
                      const std::vector<double>& weights, double bias, const std::vector<std::string>& names)
{
  auto list = [](const std::vector<double>& v) {
    std::ostringstream s;
    s << "[ ";
    for (size_t i = 0; i < v.size(); ++i)
      s << (i ? ", " : "") << v[i];
    s << " ]";
    return s.str();
  };
  std::ostringstream s;
  s << "%YAML:1.0\n---\ndescription: \"test\"\nnames: [ ";
  for (size_t i = 0; i < names.size(); ++i)
    s << (i ? ", " : "") << '"' << names[i] << '"';
  s << " ]\nmean: " << list(mean) << "\nscale: " << list(scale) << "\nweights: " << list(weights)
    << "\nbias: " << bias << "\n";
  return s.str();
}
}  // namespace

TEST(ConfidenceModel, LogisticOfKnownWeightsByHand)
{
  const size_t n = kNumConfidenceFeatures;
  std::vector<double> mean(n, 0.0), scale(n, 1.0), w(n, 0.0);
  // z = -1 + 2 * (x0 - 0.5) / 0.25 + (-1) * x8 / 2 = -1 + 2 * 0.4 / 0.25 - 0.5 = 1.7 at x0 = 0.9, x8 = 1
  mean[0] = 0.5;
  scale[0] = 0.25;
  w[0] = 2.0;
  scale[8] = 2.0;
  w[8] = -1.0;
  ConfidenceModel m;
  ASSERT_EQ(parseConfidenceModel(modelText(mean, scale, w, -1.0, confidenceFeatureNames()), &m), "");
  ConfidenceFeatures x{};
  x[0] = 0.9;
  x[8] = 1.0;
  x[3] = 7.0;  // weight 0: no effect
  EXPECT_NEAR(m.probability(x), 1.0 / (1.0 + std::exp(-1.7)), 1e-12);
  x = ConfidenceFeatures{};
  // z = -1 + 2 * (0 - 0.5) / 0.25 = -5
  EXPECT_NEAR(m.probability(x), 1.0 / (1.0 + std::exp(5.0)), 1e-12);
  EXPECT_EQ(m.description, "test");
}

TEST(ConfidenceModel, BadFilesAreRefused)
{
  const size_t n = kNumConfidenceFeatures;
  const std::vector<double> z(n, 0.0), one(n, 1.0);
  ConfidenceModel m;
  std::vector<std::string> names = confidenceFeatureNames();
  names[2] = "something_else";
  EXPECT_NE(parseConfidenceModel(modelText(z, one, z, 0.0, names), &m), "");
  EXPECT_NE(parseConfidenceModel(modelText(z, one, std::vector<double>(n - 1, 0.0), 0.0, confidenceFeatureNames()), &m),
            "");
  std::vector<double> bad_scale = one;
  bad_scale[5] = 0.0;
  EXPECT_NE(parseConfidenceModel(modelText(z, bad_scale, z, 0.0, confidenceFeatureNames()), &m), "");
  EXPECT_NE(loadConfidenceModel("/nonexistent/model.yaml", &m), "");
  EXPECT_TRUE(m.empty());  // unchanged by the failures
}

TEST(ConfidenceModel, FrozenDefaultLoads)
{
  const ConfidenceModel& m = defaultConfidenceModel();
  ASSERT_EQ(defaultConfidenceModelError(), "");
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.names, confidenceFeatureNames());
  // fitted, not the all-zero bootstrap
  double sum = 0.0;
  for (double w : m.weights)
    sum += std::abs(w);
  EXPECT_GT(sum, 0.5);
}

TEST(ConfidenceFeatures, HandWorkedValues)
{
  FigureResult f;
  f.state = TrackState::Tracked;
  f.confirmed = true;
  f.age = 15;
  f.missed = 3;
  TorsoEstimate& t = f.torso;
  t.valid = true;
  t.box = cv::Rect2f(10, 20, 20, 40);
  t.area_confidence = 0.6f;
  t.source = "matched";
  t.match_distance = 2.0;
  t.segment_index = 0;
  Segmentation& s = f.segmentation;
  s.figure_box = cv::Rect(0, 5, 40, 100);  // touches the left border only (image 320x240)
  s.figure_area = 1600.0;
  Segment torso, head, leg;
  torso.core_box = cv::Rect2f(10, 20, 20, 20);  // IoU with the box: 400 / 800
  torso.ball_radius = 10.f;
  torso.centroid = {20, 40};
  head.centroid = {20, 10};   // above the box top (20)
  leg.centroid = {20, 80};    // below its bottom (60)
  s.segments = {torso, head, leg};
  const cv::Rect2f previous(10, 30, 20, 40);  // overlap 20x30 = 600, union 1600 - 600 = 1000
  TrackerParams tp;
  tp.max_match_distance = 4.0;
  const ConfidenceFeatures x = confidenceFeatures(f, cv::Size(320, 240), &previous, tp, 3);
  const auto& n = confidenceFeatureNames();
  auto at = [&](const std::string& name) { return x[static_cast<size_t>(std::find(n.begin(), n.end(), name) - n.begin())]; };
  EXPECT_NEAR(at("area_confidence"), 0.6, 1e-6);
  EXPECT_EQ(at("source_matched"), 1.0);
  EXPECT_EQ(at("source_largest"), 0.0);
  EXPECT_EQ(at("matched"), 1.0);
  EXPECT_NEAR(at("match_distance"), 0.5, 1e-12);
  EXPECT_NEAR(at("segment_iou"), 0.5, 1e-6);
  EXPECT_NEAR(at("segments"), 0.5, 1e-12);
  EXPECT_EQ(at("head_above"), 1.0);
  EXPECT_EQ(at("legs_below"), 1.0);
  EXPECT_EQ(at("has_previous"), 1.0);
  EXPECT_NEAR(at("previous_iou"), 0.6, 1e-6);
  EXPECT_NEAR(at("figure_height"), 100.0 / 240.0, 1e-6);
  EXPECT_NEAR(at("figure_size"), std::sqrt(1600.0 / (320.0 * 240.0)), 1e-6);
  EXPECT_NEAR(at("figure_fill"), 0.4, 1e-6);
  EXPECT_NEAR(at("figure_aspect"), std::log(2.5), 1e-6);
  EXPECT_NEAR(at("border_sides"), 0.25, 1e-12);
  EXPECT_NEAR(at("box_outside"), 0.0, 1e-12);
  EXPECT_NEAR(at("age"), 0.5, 1e-12);
  EXPECT_EQ(at("confirmed"), 1.0);
  EXPECT_NEAR(at("ball_ratio"), 0.1, 1e-6);
  EXPECT_NEAR(at("box_height_ratio"), 0.4, 1e-6);
  EXPECT_NEAR(at("box_aspect"), std::log(2.0), 1e-6);
  EXPECT_NEAR(at("missed"), 0.1, 1e-12);
  EXPECT_NEAR(at("figure_fill_sq"), 0.16, 1e-6);
  EXPECT_NEAR(at("figure_aspect_sq"), std::log(2.5) * std::log(2.5), 1e-6);
  EXPECT_NEAR(at("ball_ratio_sq"), 0.01, 1e-6);
  EXPECT_NEAR(at("box_aspect_sq"), std::log(2.0) * std::log(2.0), 1e-6);
  EXPECT_NEAR(at("ball_width"), 0.5, 1e-6);  // 2 * 10 / 40
  // with the segment graph: the head must touch the torso segment, the legs be at most two links away
  SegmentLink torso_head;
  torso_head.a = 0;
  torso_head.b = 1;
  f.segmentation.links = {torso_head};  // the leg segment is linked to nothing
  const ConfidenceFeatures g = confidenceFeatures(f, cv::Size(320, 240), &previous, tp, 3);
  EXPECT_EQ(g[12], 1.0);
  EXPECT_EQ(g[13], 0.0);
  SegmentLink head_leg;  // leg two links from the torso (via the head): counts
  head_leg.a = 1;
  head_leg.b = 2;
  f.segmentation.links = {torso_head, head_leg};
  EXPECT_EQ(confidenceFeatures(f, cv::Size(320, 240), &previous, tp, 3)[13], 1.0);
  SegmentLink leg_only;  // head not adjacent to the torso: no head
  leg_only.a = 0;
  leg_only.b = 2;
  f.segmentation.links = {leg_only};
  const ConfidenceFeatures k = confidenceFeatures(f, cv::Size(320, 240), &previous, tp, 3);
  EXPECT_EQ(k[12], 0.0);
  EXPECT_EQ(k[13], 1.0);
  f.segmentation.links.clear();
  // no previous box, half the box outside the image
  t.box = cv::Rect2f(-10, 20, 20, 40);
  const ConfidenceFeatures y = confidenceFeatures(f, cv::Size(320, 240), nullptr, tp, 3);
  EXPECT_EQ(y[14], 0.0);
  EXPECT_EQ(y[15], 0.0);
  EXPECT_NEAR(y[21], 0.5, 1e-6);
}

namespace
{
// Runs frames of a drifting shape through the pipeline; the largest confidence on any figure from frame 0 on.
double maxConfidence(const std::function<void(cv::Mat&, int)>& draw, int frames, PipelineParams p = PipelineParams())
{
  Pipeline pipeline(p);
  double worst = 0.0;
  for (int i = 0; i < frames; ++i)
  {
    cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
    draw(m, i);
    const FrameResult r = pipeline.process(m, 1.0 + i / 30.0);
    EXPECT_TRUE(r.ok) << r.error;
    if (r.torso.valid && r.torso.box.area() > 0.f)
      worst = std::max(worst, static_cast<double>(r.torso.confidence));
    for (const FigureResult& f : r.figures)
      if (f.torso.valid && f.torso.box.area() > 0.f)
        worst = std::max(worst, static_cast<double>(f.torso.confidence));
  }
  return worst;
}
}  // namespace

TEST(NobodyThere, BlobAndBarGetConfidenceBelowOneTenth)
{
  const double blob = maxConfidence([](cv::Mat& m, int i) {
    cv::ellipse(m, cv::Point(100 + 2 * i, 120), cv::Size(30, 22), 10.0 * i, 0, 360, 255, cv::FILLED);
  }, 30);
  EXPECT_LT(blob, 0.1);
  const double bar = maxConfidence([](cv::Mat& m, int i) {
    cv::rectangle(m, cv::Rect(40 + i, 100, 180, 10), 255, cv::FILLED);
  }, 30);
  EXPECT_LT(bar, 0.1);
  const double vbar = maxConfidence([](cv::Mat& m, int i) {
    cv::rectangle(m, cv::Rect(150, 20 + i, 9, 150), 255, cv::FILLED);
  }, 30);
  EXPECT_LT(vbar, 0.1);
}

TEST(NobodyThere, ThesisMethodPublishesTheAreaConfidence)
{
  PipelineParams p;
  p.tracker.method = TrackerMethod::Thesis;
  Pipeline pipeline(p);
  for (int i = 0; i < 5; ++i)
  {
    const FrameResult r = pipeline.process(test::stickFigure(150 + i, 110), 1.0 + i / 30.0);
    ASSERT_TRUE(r.ok);
    ASSERT_TRUE(r.torso.valid);
    EXPECT_EQ(r.torso.confidence, r.torso.area_confidence);
    ASSERT_EQ(r.confidence_features.size(), r.figures.size());
  }
}

TEST(NobodyThere, TheModelChangesNoBox)
{
  // The confidence is computed after the tracker and fed back into nothing: boxes, sources and tracks are
  // those of the thesis's confidence (an empty model publishes the area confidence).
  PipelineParams with, without;
  without.confidence_model = ConfidenceModel();
  Pipeline a(with), b(without);
  for (int i = 0; i < 20; ++i)
  {
    cv::Mat m = test::stickFigure(120 + 3 * i, 110);
    if (i % 7 == 3)
      m.setTo(0);  // a dropped frame: held tracks
    const FrameResult ra = a.process(m, 1.0 + i / 30.0), rb = b.process(m, 1.0 + i / 30.0);
    ASSERT_EQ(ra.figures.size(), rb.figures.size());
    for (size_t k = 0; k < ra.figures.size(); ++k)
    {
      EXPECT_EQ(ra.figures[k].torso.box, rb.figures[k].torso.box);
      EXPECT_EQ(ra.figures[k].torso.source, rb.figures[k].torso.source);
      EXPECT_EQ(ra.figures[k].torso.area_confidence, rb.figures[k].torso.confidence);
    }
    EXPECT_EQ(ra.primary, rb.primary);
  }
}
