// The depth front end's fast per-frame path against a straightforward per-pixel implementation of the same
// rules (the one it replaced): the silhouette and the background must be the same, bit for bit, frame by
// frame, for both encodings, odd image widths, every cleaning option and a person who leaves.
#include <torso_tracker/depth_silhouette.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace torso_tracker
{
namespace
{
float metresOf(const cv::Mat& depth, int r, int c)
{
  return depthMetres(depth, r, c);
}

// The rules of DepthSilhouette written pixel by pixel with cv::morphologyEx (no speed-ups).
class ReferenceDepthSilhouette
{
public:
  explicit ReferenceDepthSilhouette(const DepthSilhouetteParams& p) : p_(p) {}

  void apply(const cv::Mat& depth, cv::Mat& silhouette)
  {
    if (depth.size() != bg_.size())
    {
      bg_ = cv::Mat::zeros(depth.size(), CV_32FC1);
      samples_.assign(static_cast<size_t>(depth.total()), {});
      frames_ = 0;
      taken_ = 0;
      initialised_ = false;
    }
    if (!initialised_ && frames_ % static_cast<uint64_t>(p_.init_stride) == 0)
    {
      ++taken_;
      for (int r = 0; r < depth.rows; ++r)
        for (int c = 0; c < depth.cols; ++c)
        {
          const float z = metresOf(depth, r, c);
          samples_[static_cast<size_t>(r * depth.cols + c)].push_back(z);
          bg_.at<float>(r, c) = std::max(bg_.at<float>(r, c), z);
        }
    }
    ++frames_;
    cv::Mat mask(depth.size(), CV_8UC1), invalid(depth.size(), CV_8UC1);
    classify(depth, mask, invalid);
    if (!initialised_ && taken_ >= p_.init_frames)
      finishLearning();
    clean(mask, invalid, silhouette);
  }
  const cv::Mat& background() const { return bg_; }

private:
  void classify(const cv::Mat& depth, cv::Mat& mask, cv::Mat& invalid)
  {
    const float lo = static_cast<float>(p_.min_range), hi = static_cast<float>(p_.max_range);
    const float a = static_cast<float>(p_.margin_base), b = static_cast<float>(p_.margin_quadratic);
    const float rate = initialised_ ? static_cast<float>(p_.learning_rate) : 0.0f;
    for (int r = 0; r < depth.rows; ++r)
      for (int c = 0; c < depth.cols; ++c)
      {
        const float z = metresOf(depth, r, c);
        float& bg = bg_.at<float>(r, c);
        const float margin = a + b * z * z;
        const bool in_range = z >= lo && z <= hi;
        uint8_t fg = 0;
        if (z <= 0.0f)
          fg = 0;
        else if (bg <= 0.0f)
          fg = in_range && p_.unknown_is_foreground ? 255 : 0;
        else if (bg - z > margin)
          fg = in_range ? 255 : 0;
        else if (z - bg > margin && initialised_)
          bg = z;
        else
          bg += rate * (z - bg);
        mask.at<uint8_t>(r, c) = fg;
        invalid.at<uint8_t>(r, c) = z <= 0.0f ? 255 : 0;
      }
  }

  void finishLearning()
  {
    for (size_t i = 0; i < samples_.size(); ++i)
    {
      std::vector<float> v;
      for (float z : samples_[i])
        if (z > 0.0f)
          v.push_back(z);
      float bg = 0.0f;
      if (!v.empty())
      {
        std::sort(v.begin(), v.end());
        bg = v[static_cast<size_t>(std::lround(p_.background_quantile * (v.size() - 1)))];
      }
      reinterpret_cast<float*>(bg_.data)[i] = bg;
    }
    samples_.clear();
    initialised_ = true;
  }

  void clean(const cv::Mat& mask, const cv::Mat& invalid, cv::Mat& silhouette) const
  {
    const auto kernel = [](int s) {
      return s > 1 ? cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(s, s)) : cv::Mat();
    };
    const cv::Point anchor(-1, -1);
    cv::Mat opened = mask.clone();
    if (p_.open_size > 1)
      cv::morphologyEx(mask, opened, cv::MORPH_OPEN, kernel(p_.open_size), anchor, 1, cv::BORDER_CONSTANT, 0);
    silhouette = opened.clone();
    if (p_.close_size > 1)
      cv::morphologyEx(opened, silhouette, cv::MORPH_CLOSE, kernel(p_.close_size), anchor, 1, cv::BORDER_CONSTANT,
                       0);
    if (p_.fill_edge_holes)
    {
      cv::Mat grown;
      cv::dilate(silhouette, grown, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)), anchor, 1,
                 cv::BORDER_CONSTANT, 0);
      silhouette |= grown & invalid;
    }
  }

  DepthSilhouetteParams p_;
  cv::Mat bg_;
  std::vector<std::vector<float>> samples_;
  uint64_t frames_ = 0;
  int taken_ = 0;
  bool initialised_ = false;
};

// Frame i of a scene [m]: a noisy wall at 4 m with a never-valid window, a box that stands there while the
// background is learnt and then leaves, a walking person at 2.5 m, holes, too-near and too-far pixels, and
// (32FC1) NaN, inf and negative values.
cv::Mat sceneFrame(cv::Size size, int i, cv::RNG& rng, bool metres)
{
  cv::Mat z(size, CV_32FC1);
  rng.fill(z, cv::RNG::NORMAL, 4.0, 0.03);
  z(cv::Rect(0, 0, size.width / 6 + 1, size.height / 4 + 1)).setTo(0.0f);  // window: no return
  if (i < 30)
    z(cv::Rect(size.width * 3 / 4, size.height / 2, size.width / 5, size.height / 3)).setTo(3.0f);
  const int x = (size.width * (5 + 3 * i)) / 200 % size.width;
  cv::ellipse(z, cv::Point(x, size.height / 2), cv::Size(size.width / 14 + 1, size.height / 4 + 1), 0, 0, 360,
              cv::Scalar(2.5), cv::FILLED);
  cv::Mat u(size, CV_32FC1);
  rng.fill(u, cv::RNG::UNIFORM, 0.0, 1.0);
  z.setTo(0.0f, u < 0.03);
  z.setTo(0.2f, u > 0.995);   // nearer than min_range
  z.setTo(9.5f, (u > 0.99) & (u <= 0.995));  // farther than max_range
  if (!metres)
  {
    cv::Mat mm;
    z.convertTo(mm, CV_16UC1, 1000.0);
    return mm;
  }
  z.setTo(std::numeric_limits<float>::quiet_NaN(), (u > 0.03) & (u < 0.035));
  z.setTo(std::numeric_limits<float>::infinity(), (u > 0.035) & (u < 0.037));
  z.setTo(-1.0f, (u > 0.037) & (u < 0.039));
  return z;
}

bool same(const cv::Mat& a, const cv::Mat& b)
{
  if (a.size() != b.size() || a.type() != b.type())
    return false;
  for (int r = 0; r < a.rows; ++r)
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0)
      return false;
  return true;
}

void expectSameAsReference(const DepthSilhouetteParams& p, cv::Size size, bool metres, int frames)
{
  DepthSilhouette fast(p);
  ReferenceDepthSilhouette reference(p);
  cv::RNG rng(11);
  cv::Mat a, b;
  for (int i = 0; i < frames; ++i)
  {
    const cv::Mat depth = sceneFrame(size, i, rng, metres);
    fast.apply(depth, a);
    reference.apply(depth, b);
    ASSERT_TRUE(same(a, b)) << "silhouette differs at frame " << i << " (" << size << (metres ? ", 32FC1" : ", 16UC1")
                            << ", open " << p.open_size << ", close " << p.close_size << ")";
    ASSERT_TRUE(same(fast.background(), reference.background())) << "background differs at frame " << i;
  }
}
}  // namespace

TEST(DepthSilhouetteFastPath, SameSilhouetteAndBackgroundAsThePixelByPixelRulesWithDefaults)
{
  for (bool metres : {false, true})
    for (cv::Size size : {cv::Size(640, 480), cv::Size(97, 61), cv::Size(17, 5)})
      expectSameAsReference(DepthSilhouetteParams(), size, metres, 70);
}

TEST(DepthSilhouetteFastPath, SameSilhouetteAndBackgroundForEveryCleaningOption)
{
  DepthSilhouetteParams p;
  p.init_frames = 6;
  p.init_stride = 1;
  p.learning_rate = 0.2;
  for (int open : {0, 1, 3, 5, 7})
    for (int close : {0, 2, 3, 5, 9})
      for (bool fill : {false, true})
      {
        p.open_size = open;
        p.close_size = close;
        p.fill_edge_holes = fill;
        p.unknown_is_foreground = !fill;
        expectSameAsReference(p, cv::Size(83, 47), (open + close) % 2 == 1, 40);
      }
}
}  // namespace torso_tracker
