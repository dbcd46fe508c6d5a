// Camera front end: background subtraction, shadow removal and morphology on synthetic frames.
#include <torso_tracker/background_subtraction.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace torso_tracker
{
namespace
{

const cv::Size kSize(160, 120);

// A static, strongly coloured texture (blurred noise), the same for every call.
cv::Mat texturedBackground()
{
  cv::RNG rng(12345);
  cv::Mat noise(kSize / 4, CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(40), cv::Scalar::all(220));
  cv::Mat bg;
  cv::resize(noise, bg, kSize, 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(bg, bg, cv::Size(0, 0), 1.0);
  return bg;
}

// Frame `i`: the background with sensor noise (sigma 2) and, if `with_rect`, a grey rectangle moving right.
cv::Mat frame(const cv::Mat& bg, int i, cv::Rect* rect_out, bool with_rect = true)
{
  cv::Mat f = bg.clone();
  cv::Mat noise(f.size(), CV_16SC3);
  cv::RNG rng(1000 + i);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(2));
  cv::Mat f16;
  f.convertTo(f16, CV_16SC3);
  f16 += noise;
  f16.convertTo(f, CV_8UC3);  // saturating
  // Moves 3 px a frame, so each pixel is covered for 10 frames: slow enough to test that a moving figure
  // is not learnt into the background, fast enough that the default model does not absorb it.
  const cv::Rect rect(5 + 3 * (i % 40), 30, 30, 50);
  if (with_rect)
  {
    // Two grey levels outside the texture's range, so the figure has an inner edge.
    f(rect).setTo(cv::Scalar::all(20));
    f(cv::Rect(rect.x, rect.y, rect.width, rect.height / 2)).setTo(cv::Scalar::all(240));
  }
  if (rect_out)
    *rect_out = rect;
  return f;
}

double iou(const cv::Mat& mask, const cv::Rect& rect)
{
  cv::Mat truth = cv::Mat::zeros(mask.size(), CV_8UC1);
  truth(rect).setTo(255);
  const double inter = cv::countNonZero(mask & truth);
  const double uni = cv::countNonZero(mask | truth);
  return uni > 0 ? inter / uni : 0.0;
}

// Warm-up: `n` frames of the background alone.
void warmUp(BackgroundSubtraction& bs, const cv::Mat& bg, int n)
{
  cv::Mat sil;
  for (int i = 0; i < n; ++i)
    bs.apply(frame(bg, i, nullptr, false), sil);
}

class BackgroundSubtractionMethods : public ::testing::TestWithParam<BackgroundMethod>
{
};

TEST_P(BackgroundSubtractionMethods, MovingRectangleSilhouetteHasIouAtLeast08AfterWarmUp)
{
  BackgroundSubtractionParams p;
  p.method = GetParam();
  BackgroundSubtraction bs(p);
  const cv::Mat bg = texturedBackground();
  warmUp(bs, bg, 100);
  cv::Mat sil;
  double worst = 1.0;
  for (int i = 0; i < 40; ++i)
  {
    cv::Rect rect;
    const cv::Mat f = frame(bg, 100 + i, &rect);
    bs.apply(f, sil);
    ASSERT_EQ(sil.type(), CV_8UC1);
    ASSERT_EQ(sil.size(), kSize);
    if (i >= 5)
      worst = std::min(worst, iou(sil, rect));
  }
  EXPECT_GE(worst, 0.8);
  // Only 0 and 255 in the output.
  EXPECT_EQ(cv::countNonZero(sil == 0) + cv::countNonZero(sil == 255), sil.rows * sil.cols);
}

TEST_P(BackgroundSubtractionMethods, DarkenedBackgroundRegionIsShadowNotForeground)
{
  const cv::Mat bg = texturedBackground();
  const cv::Rect shadow(60, 40, 50, 40);
  auto run = [&](bool remove_shadows, cv::Mat* raw) {
    BackgroundSubtractionParams p;
    p.method = GetParam();
    p.remove_shadows = remove_shadows;
    BackgroundSubtraction bs(p);
    warmUp(bs, bg, 60);
    cv::Mat f = frame(bg, 500, nullptr, false);
    cv::Mat region = f(shadow);
    region.convertTo(region, -1, 0.65, 0.0);  // 65 % brightness, same chromaticity
    cv::Mat sil;
    bs.apply(f, sil, raw);
    return sil;
  };
  cv::Mat raw;
  const cv::Mat removed = run(true, &raw);
  const double area = shadow.area();
  EXPECT_LT(cv::countNonZero(removed(shadow)) / area, 0.05) << "shadow pixels reported as foreground";
  EXPECT_GT(cv::countNonZero(raw(shadow) == kShadowValue) / area, 0.8) << "the model did not see a shadow";
  // Without shadow detection the same darkening is foreground: the check above is not vacuous.
  const cv::Mat kept = run(false, nullptr);
  EXPECT_GT(cv::countNonZero(kept(shadow)) / area, 0.8);
}

INSTANTIATE_TEST_SUITE_P(MOG2AndKNN, BackgroundSubtractionMethods,
                         ::testing::Values(BackgroundMethod::MOG2, BackgroundMethod::KNN),
                         [](const ::testing::TestParamInfo<BackgroundMethod>& info) {
                           return info.param == BackgroundMethod::MOG2 ? std::string("MOG2") : std::string("KNN");
                         });

TEST(BackgroundSubtraction, GreyInputGivesTheRectangle)
{
  BackgroundSubtraction bs;
  const cv::Mat bg = texturedBackground();
  cv::Mat grey, sil;
  for (int i = 0; i < 100; ++i)
  {
    cv::cvtColor(frame(bg, i, nullptr, false), grey, cv::COLOR_BGR2GRAY);
    bs.apply(grey, sil);
  }
  cv::Rect rect;
  for (int i = 0; i < 10; ++i)
  {
    cv::cvtColor(frame(bg, 100 + i, &rect), grey, cv::COLOR_BGR2GRAY);
    bs.apply(grey, sil);
  }
  EXPECT_GE(iou(sil, rect), 0.8);
}

TEST(BackgroundSubtraction, OpeningRemovesIsolatedPixelsThatTheRawMaskHas)
{
  const cv::Mat bg(kSize, CV_8UC3, cv::Scalar(90, 140, 60));
  auto run = [&](int open_size, cv::Mat* raw) {
    BackgroundSubtractionParams p;
    p.open_size = open_size;
    p.close_size = 0;
    BackgroundSubtraction bs(p);
    cv::Mat sil;
    for (int i = 0; i < 30; ++i)
      bs.apply(bg, sil);
    cv::Mat f = bg.clone();
    for (int k = 0; k < 20; ++k)
      f.at<cv::Vec3b>(10 + 5 * k, 7 + 7 * k) = cv::Vec3b(255, 255, 255);
    bs.apply(f, sil, raw);
    return sil;
  };
  cv::Mat raw;
  EXPECT_EQ(cv::countNonZero(run(3, &raw)), 0);
  EXPECT_EQ(cv::countNonZero(raw == 255), 20);
  EXPECT_EQ(cv::countNonZero(run(0, nullptr)), 20);
}

TEST(BackgroundSubtraction, ClosingFillsAOnePixelCrackInTheFigure)
{
  const cv::Mat bg(kSize, CV_8UC3, cv::Scalar(90, 140, 60));
  auto run = [&](int close_size) {
    BackgroundSubtractionParams p;
    p.open_size = 0;
    p.close_size = close_size;
    BackgroundSubtraction bs(p);
    cv::Mat sil;
    for (int i = 0; i < 30; ++i)
      bs.apply(bg, sil);
    cv::Mat f = bg.clone();
    f(cv::Rect(40, 30, 40, 50)).setTo(cv::Scalar(250, 250, 250));
    f(cv::Rect(40, 55, 40, 1)).setTo(cv::Scalar(90, 140, 60));  // a background-coloured crack
    bs.apply(f, sil);
    return sil;
  };
  EXPECT_EQ(cv::countNonZero(run(5)(cv::Rect(45, 55, 30, 1))), 30);
  EXPECT_EQ(cv::countNonZero(run(0)(cv::Rect(45, 55, 30, 1))), 0);
}

// vtest.avi: a barrier tape across the yard is foreground (it flutters) and joins the heads of people under it
// into one blob. A vertical opening drops the band and keeps the people, so they are two figures again.
TEST(BackgroundSubtraction, VerticalOpeningDropsAThinHorizontalBandBetweenTwoFiguresAndKeepsThem)
{
  const cv::Mat bg(kSize, CV_8UC3, cv::Scalar(90, 140, 60));
  auto run = [&](int open_vertical) {
    BackgroundSubtractionParams p;
    p.open_vertical = open_vertical;
    BackgroundSubtraction bs(p);
    cv::Mat sil;
    for (int i = 0; i < 30; ++i)
      bs.apply(bg, sil);
    cv::Mat f = bg.clone();
    f(cv::Rect(30, 30, 20, 60)).setTo(cv::Scalar(250, 250, 250));   // two upright figures
    f(cv::Rect(100, 30, 20, 60)).setTo(cv::Scalar(250, 250, 250));
    f(cv::Rect(0, 35, kSize.width, 4)).setTo(cv::Scalar(250, 250, 250));  // a tape 4 px thick across
    bs.apply(f, sil);
    return sil;
  };
  auto components = [](const cv::Mat& sil) {
    cv::Mat labels;
    return cv::connectedComponents(sil, labels) - 1;  // without the background
  };
  const cv::Mat opened = run(9), plain = run(0);
  EXPECT_EQ(components(plain), 1);
  EXPECT_EQ(components(opened), 2);
  EXPECT_EQ(cv::countNonZero(opened(cv::Rect(60, 30, 30, 12))), 0);           // no band between them
  EXPECT_GE(iou(opened, cv::Rect(30, 30, 20, 60)) + iou(opened, cv::Rect(100, 30, 20, 60)), 2 * 0.45);
  EXPECT_GE(cv::countNonZero(opened(cv::Rect(30, 30, 20, 60))), 0.95 * 20 * 60);  // each figure kept whole
  EXPECT_GE(cv::countNonZero(opened(cv::Rect(100, 30, 20, 60))), 0.95 * 20 * 60);
}

TEST(BackgroundSubtraction, ZeroLearningRateKeepsAStoppedObjectAsForeground)
{
  const cv::Mat bg = texturedBackground();
  auto foreground_after = [&](double rate) {
    BackgroundSubtractionParams p;
    BackgroundSubtraction bs(p);
    warmUp(bs, bg, 40);
    p.learning_rate = rate;
    EXPECT_EQ(bs.setParams(p), "");
    cv::Mat sil;
    cv::Rect rect;
    for (int i = 0; i < 60; ++i)
      bs.apply(frame(bg, 0, &rect), sil);  // the rectangle stands still
    return iou(sil, rect);
  };
  EXPECT_GE(foreground_after(0.0), 0.8);
  EXPECT_LT(foreground_after(0.2), 0.2);  // a fast model absorbs it into the background
}

TEST(BackgroundSubtraction, ChangingTheImageSizeRestartsTheModel)
{
  BackgroundSubtraction bs;
  cv::Mat sil;
  const cv::Mat bg = texturedBackground();
  warmUp(bs, bg, 5);
  EXPECT_EQ(bs.framesSeen(), 5u);
  cv::Mat small;
  cv::resize(bg, small, kSize / 2);
  bs.apply(small, sil);
  EXPECT_EQ(bs.framesSeen(), 1u);
  EXPECT_EQ(sil.size(), kSize / 2);
  cv::Mat grey;
  cv::cvtColor(small, grey, cv::COLOR_BGR2GRAY);
  bs.apply(grey, sil);
  EXPECT_EQ(bs.framesSeen(), 1u);
}

TEST(BackgroundSubtraction, MethodChangeRebuildsButThresholdChangeKeepsTheModel)
{
  BackgroundSubtraction bs;
  warmUp(bs, texturedBackground(), 5);
  BackgroundSubtractionParams p = bs.params();
  p.var_threshold = 25.0;
  p.open_size = 5;
  EXPECT_EQ(bs.setParams(p), "");
  EXPECT_EQ(bs.framesSeen(), 5u);
  p.method = BackgroundMethod::KNN;
  EXPECT_EQ(bs.setParams(p), "");
  EXPECT_EQ(bs.framesSeen(), 0u);
}

TEST(BackgroundSubtraction, InvalidParametersAreRejectedAndTheOldOnesKept)
{
  BackgroundSubtractionParams bad;
  bad.history = 0;
  EXPECT_NE(validateBackgroundParams(bad), "");
  EXPECT_THROW(BackgroundSubtraction{bad}, std::invalid_argument);
  BackgroundSubtraction bs;
  for (auto mutate : {+[](BackgroundSubtractionParams& q) { q.shadow_threshold = 1.0; },
                      +[](BackgroundSubtractionParams& q) { q.learning_rate = -0.5; },
                      +[](BackgroundSubtractionParams& q) { q.var_threshold = 0.0; },
                      +[](BackgroundSubtractionParams& q) { q.close_size = 60; },
                      +[](BackgroundSubtractionParams& q) { q.open_vertical = -1; },
                      +[](BackgroundSubtractionParams& q) { q.method = static_cast<BackgroundMethod>(7); }})
  {
    BackgroundSubtractionParams q;
    mutate(q);
    EXPECT_NE(bs.setParams(q), "");
  }
  EXPECT_EQ(bs.params().shadow_threshold, BackgroundSubtractionParams().shadow_threshold);
  EXPECT_EQ(bs.params().close_size, BackgroundSubtractionParams().close_size);
}

TEST(BackgroundSubtraction, EmptyOrUnsupportedImagesThrowInvalidArgument)
{
  BackgroundSubtraction bs;
  cv::Mat sil;
  EXPECT_THROW(bs.apply(cv::Mat(), sil), std::invalid_argument);
  EXPECT_THROW(bs.apply(cv::Mat(kSize, CV_16UC1, cv::Scalar(0)), sil), std::invalid_argument);
  EXPECT_THROW(bs.apply(cv::Mat(kSize, CV_8UC4, cv::Scalar(0)), sil), std::invalid_argument);
}

TEST(BackgroundSubtraction, DebugImageIsBgrOfTheInputSize)
{
  BackgroundSubtraction bs;
  const cv::Mat bg = texturedBackground();
  warmUp(bs, bg, 10);
  cv::Mat sil, raw;
  const cv::Mat f = frame(bg, 50, nullptr);
  bs.apply(f, sil, &raw);
  const cv::Mat dbg = drawSilhouetteDebug(f, raw, sil);
  EXPECT_EQ(dbg.type(), CV_8UC3);
  EXPECT_EQ(dbg.size(), f.size());
  EXPECT_GT(cv::norm(dbg, f, cv::NORM_L1), 0.0);  // something was drawn
}

}  // namespace
}  // namespace torso_tracker
