// Camera front end on a real scene: people in view from the first frame, people who stop, small figures.
#include <torso_tracker/background_subtraction.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <vector>

namespace torso_tracker
{
namespace
{

cv::Mat texture(cv::Size size)
{
  cv::RNG rng(777);
  cv::Mat noise(size / 4, CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(40), cv::Scalar::all(220));
  cv::Mat bg;
  cv::resize(noise, bg, size, 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(bg, bg, cv::Size(0, 0), 1.0);
  return bg;
}

// Frame i: the background with sensor noise (sigma 2) and a two-tone figure at `rect`.
cv::Mat scene(const cv::Mat& bg, int i, const cv::Rect& rect)
{
  cv::Mat f16;
  bg.convertTo(f16, CV_16SC3);
  cv::Mat noise(bg.size(), CV_16SC3);
  cv::RNG rng(5000 + i);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(2));
  f16 += noise;
  cv::Mat f;
  f16.convertTo(f, CV_8UC3);
  if (rect.area() > 0)
  {
    f(rect).setTo(cv::Scalar::all(20));
    f(cv::Rect(rect.x, rect.y, rect.width, rect.height / 2)).setTo(cv::Scalar::all(240));
  }
  return f;
}

// A figure walking right 3 px a frame from frame 0 on: each pixel is covered for 10 frames.
cv::Rect walker(int i) { return cv::Rect(5 + 3 * i, 30, 30, 50); }

double iou(const cv::Mat& mask, const cv::Rect& rect)
{
  cv::Mat truth = cv::Mat::zeros(mask.size(), CV_8UC1);
  truth(rect & cv::Rect(0, 0, mask.cols, mask.rows)).setTo(255);
  const double inter = cv::countNonZero(mask & truth);
  const double uni = cv::countNonZero(mask | truth);
  return uni > 0 ? inter / uni : 0.0;
}

const cv::Size kScene(200, 120);

TEST(BackgroundInit, FigureInViewFromFrameZeroIsForegroundInFrameOneAfterPriming)
{
  const cv::Mat bg = texture(kScene);
  std::vector<cv::Mat> samples;
  for (int i = 0; i < 40; i += 4)  // 10 samples over 40 frames: the walker is in 3 of them at most
    samples.push_back(scene(bg, i, walker(i)));
  BackgroundSubtractionParams p;
  p.learning_rate = 0.002;
  BackgroundSubtraction primed(p);
  primed.prime(samples);
  EXPECT_TRUE(primed.initialised());
  cv::Mat sil;
  primed.apply(scene(bg, 1, walker(1)), sil);
  EXPECT_GE(iou(sil, walker(1)), 0.8);

  // Without the median the model learns frame 0, walker included: the check above is not vacuous.
  BackgroundSubtraction plain(p);
  plain.apply(scene(bg, 0, walker(0)), sil);
  plain.apply(scene(bg, 1, walker(1)), sil);
  EXPECT_LT(iou(sil, walker(1)), 0.5);
}

TEST(BackgroundInit, OnlineInitialMedianFindsAFigureInViewFromFrameZeroOnceItsSamplesAreTaken)
{
  const cv::Mat bg = texture(kScene);
  BackgroundSubtractionParams p;
  p.learning_rate = 0.002;
  p.init_frames = 10;
  p.init_stride = 4;
  BackgroundSubtraction bs(p);
  cv::Mat sil;
  for (int i = 0; i < 37; ++i)
  {
    EXPECT_FALSE(bs.initialised()) << "frame " << i;
    bs.apply(scene(bg, i, walker(i)), sil);
  }
  EXPECT_TRUE(bs.initialised()) << "10 samples, one every 4 frames, are complete at frame 36";
  for (int i = 37; i < 45; ++i)
  {
    bs.apply(scene(bg, i, walker(i)), sil);
    EXPECT_GE(iou(sil, walker(i)), 0.8) << "frame " << i;
  }
}

TEST(BackgroundInit, DuringTheInitialSamplesAMovedFigureIsForeground)
{
  const cv::Mat bg = texture(kScene);
  BackgroundSubtractionParams p;
  p.init_frames = 10;
  p.init_stride = 4;
  BackgroundSubtraction bs(p);
  cv::Mat sil;
  bs.apply(scene(bg, 0, cv::Rect()), sil);
  for (int i = 1; i <= 8; ++i)
    bs.apply(scene(bg, i, cv::Rect()), sil);  // 3 samples of the empty scene (0, 4, 8)
  bs.apply(scene(bg, 9, walker(9)), sil);
  EXPECT_FALSE(bs.initialised());
  EXPECT_GE(iou(sil, walker(9)), 0.8);
}

int framesStillForeground(double rate)
{
  const cv::Mat bg = texture(kScene);
  BackgroundSubtractionParams p;
  p.learning_rate = rate;
  BackgroundSubtraction bs(p);
  bs.prime({scene(bg, 0, cv::Rect()), scene(bg, 1, cv::Rect()), scene(bg, 2, cv::Rect())});
  const cv::Rect still(80, 30, 30, 50);
  cv::Mat sil;
  for (int i = 0; i < 500; ++i)
  {
    bs.apply(scene(bg, 10 + i, still), sil);
    if (iou(sil, still) < 0.5)
      return i;
  }
  return 500;
}

TEST(BackgroundInit, FigureThatStopsStaysForegroundForFortyFramesAtTheDefaultRate)
{
  EXPECT_GE(framesStillForeground(0.002), 40);  // config/silhouette.yaml's rate
  EXPECT_LT(framesStillForeground(0.05), 40);   // a fast model absorbs it: the check can fail
}

TEST(BackgroundInit, SmallFigureOfSeventyPixelsAtFullResolutionSurvivesTheMorphology)
{
  const cv::Mat bg = texture(cv::Size(768, 576));
  std::vector<cv::Mat> samples;
  for (int i = 0; i < 5; ++i)
    samples.push_back(scene(bg, i, cv::Rect()));
  BackgroundSubtractionParams p;
  p.learning_rate = 0.002;
  BackgroundSubtraction bs(p);
  bs.prime(samples);
  const cv::Rect small(400, 100, 18, 70);
  cv::Mat sil;
  bs.apply(scene(bg, 9, small), sil);
  EXPECT_GE(iou(sil, small), 0.8);
}

TEST(BackgroundInit, PrimingRejectsAnEmptyListAndMixedSizes)
{
  BackgroundSubtraction bs;
  EXPECT_THROW(bs.prime({}), std::invalid_argument);
  EXPECT_THROW(bs.prime({cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(1)), cv::Mat(10, 12, CV_8UC3)}),
               std::invalid_argument);
}

TEST(BackgroundInit, MedianImageIsThePerPixelLowerMiddleValue)
{
  std::vector<cv::Mat> frames;
  for (int v : {9, 1, 200, 5})
    frames.push_back(cv::Mat(2, 3, CV_8UC1, cv::Scalar(v)));
  EXPECT_EQ(cv::countNonZero(medianImage(frames) != 5), 0);
  frames.push_back(cv::Mat(2, 3, CV_8UC1, cv::Scalar(7)));
  EXPECT_EQ(cv::countNonZero(medianImage(frames) != 7), 0);
}

// vtest.avi: where a group stands at the lamp post and others walk past, people cover the ground in more than
// half of the priming samples, but no one of them in as many as the ground shows; the median is a person (a
// ghost blob at the start), the densest group is the ground.
TEST(BackgroundInit, DensestMedianIsTheBackgroundWhereDifferentPeopleCoverMoreThanHalfOfTheFrames)
{
  std::vector<cv::Mat> frames;
  for (int v : {100, 30, 102, 30, 60, 99, 30, 60, 101, 60})  // ground 4 times, two people 3 times each
    frames.push_back(cv::Mat(2, 3, CV_8UC3, cv::Scalar(v, v, v)));
  EXPECT_EQ(cv::countNonZero(medianImage(frames).reshape(1) != 60), 0);  // the median is the second person
  EXPECT_EQ(cv::countNonZero(densestMedianImage(frames, 20).reshape(1) != 100), 0);
  EXPECT_THROW(densestMedianImage({}, 20), std::invalid_argument);
  EXPECT_THROW(densestMedianImage(frames, -1), std::invalid_argument);  // no sample would be its own partner
}

// The offline start uses it: a pixel where two people stood through 60 % of the priming frames is not a ghost.
TEST(BackgroundInit, PrimingFromFramesWherePeopleCoverMostOfARegionLeavesNoGhostThere)
{
  const cv::Mat bg(cv::Size(160, 120), CV_8UC3, cv::Scalar(90, 140, 60));
  std::vector<cv::Mat> samples;
  const cv::Rect region(60, 40, 20, 40);
  for (int i = 0; i < 10; ++i)
  {
    cv::Mat f = bg.clone();
    if (i % 5 == 1 || i % 5 == 2 || i % 5 == 3)
      f(region).setTo(i % 2 ? cv::Scalar(20, 20, 20) : cv::Scalar(48, 48, 48));  // both darker: the median is one
    samples.push_back(f);
  }
  BackgroundSubtractionParams p;
  p.learning_rate = 0.002;  // the camera configuration's: the first frame is judged by the primed model
  BackgroundSubtraction bs(p);
  bs.prime(samples);
  cv::Mat sil;
  bs.apply(bg, sil);
  EXPECT_EQ(cv::countNonZero(sil(region)), 0);
  cv::Mat person = bg.clone();
  person(region).setTo(cv::Scalar(20, 20, 20));
  bs.apply(person, sil);
  EXPECT_GE(cv::countNonZero(sil(region)), 0.9 * region.area());  // and a person there is seen
}

}  // namespace
}  // namespace torso_tracker

namespace torso_tracker
{
TEST(BackgroundInit, ModelAtHalfWidthGivesAFullSizeSilhouetteOfTheFigure)
{
  const cv::Mat bg = texture(cv::Size(768, 576));
  BackgroundSubtractionParams p;
  p.learning_rate = 0.002;
  p.model_width = 384;
  BackgroundSubtraction bs(p);
  bs.prime({scene(bg, 0, cv::Rect()), scene(bg, 1, cv::Rect()), scene(bg, 2, cv::Rect())});
  const cv::Rect small(400, 100, 18, 70);
  cv::Mat sil, raw;
  bs.apply(scene(bg, 9, small), sil, &raw);
  ASSERT_EQ(sil.size(), cv::Size(768, 576));
  ASSERT_EQ(raw.size(), cv::Size(768, 576));
  EXPECT_GE(iou(sil, small), 0.75);
  p.model_width = 10;
  EXPECT_NE(bs.setParams(p), "") << "a width below 16 is refused";
}
}  // namespace torso_tracker

namespace torso_tracker
{
namespace
{
// Frames a figure that stops in an empty, primed scene stays foreground (IoU >= 0.5), up to `limit`.
int framesStoppedFigureStaysForeground(int hold_still_frames, int limit)
{
  const cv::Mat bg = texture(kScene);
  BackgroundSubtractionParams p;
  p.learning_rate = 0.002;
  p.hold_still_frames = hold_still_frames;
  BackgroundSubtraction bs(p);
  bs.prime({scene(bg, 0, cv::Rect()), scene(bg, 1, cv::Rect()), scene(bg, 2, cv::Rect())});
  cv::Mat sil;
  for (int i = 0; i < 20; ++i)  // walks in, then stops at x = 80
    bs.apply(scene(bg, 10 + i, cv::Rect(20 + 3 * i, 30, 30, 50)), sil);
  const cv::Rect still(80, 30, 30, 50);
  for (int i = 0; i < limit; ++i)
  {
    bs.apply(scene(bg, 30 + i, still), sil);
    if (iou(sil, still) < 0.5)
      return i;
  }
  return limit;
}
}  // namespace

TEST(BackgroundInit, WithHoldStillAFigureThatStopsStaysForegroundForThreeHundredFrames)
{
  EXPECT_GE(framesStoppedFigureStaysForeground(300, 320), 290);
  // Without it the model absorbs the figure within about 50 frames: the check can fail.
  EXPECT_LT(framesStoppedFigureStaysForeground(0, 320), 100);
}

TEST(BackgroundInit, WithHoldStillALastingChangeIsLearntAfterTheHoldFrames)
{
  EXPECT_LT(framesStoppedFigureStaysForeground(100, 400), 250);  // 100 frames held, then about 50 to learn it
}
}  // namespace torso_tracker
