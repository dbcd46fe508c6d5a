// Erosion and dilation of binary images stored as bits (64 pixels a word): the depth front end's opening
// and closing without a pass over bytes per kernel cell. ROS-free: OpenCV only.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace torso_tracker
{
/// A structuring element as one run of columns per non-empty kernel row, relative to the anchor at the
/// kernel's centre (cv's anchor (-1, -1)): row dy covers columns x0..x1.
struct KernelRuns
{
  struct Run
  {
    int dy, x0, x1;
  };
  std::vector<Run> runs;
};

/// False when some kernel row is not one run of non-zero cells (then the caller uses OpenCV).
bool kernelRuns(const cv::Mat& kernel, KernelRuns* out);

/// A binary image, one bit a pixel: bit c % 64 of word c / 64 of a row is pixel c; bits past the width are 0.
class BitImage
{
public:
  void create(cv::Size size);
  cv::Size size() const { return size_; }
  int words() const { return words_; }
  uint64_t* row(int r) { return bits_.data() + static_cast<size_t>(r) * static_cast<size_t>(words_); }
  const uint64_t* row(int r) const { return bits_.data() + static_cast<size_t>(r) * static_cast<size_t>(words_); }
  /// Pixel set where `mask` (CV_8UC1, this size) is non-zero.
  void fromMask(const cv::Mat& mask);
  /// `mask` (CV_8UC1, this size, already allocated) = 255 where set, 0 elsewhere.
  void toMask(cv::Mat& mask) const;
  /// Clears the bits past the width in every row.
  void clearTail();

private:
  std::vector<uint64_t> bits_;
  cv::Size size_;
  int words_ = 0;
};

/// Reused buffers of morph(): one bit image per distinct horizontal run.
struct MorphScratch
{
  std::vector<BitImage> horizontal;
  std::vector<const BitImage*> rows_of;  ///< per kernel run, the image its rows come from
};

/// dst = the dilation (or, dilate false, the erosion) of src by the kernel, the border constant 0 (as
/// cv::dilate / cv::erode with BORDER_CONSTANT and value 0). dst must not be src; created at src's size.
/// The kernel's runs must lie within 63 columns of the anchor (a kernel of at most 127 columns).
void morphBits(const BitImage& src, BitImage& dst, const KernelRuns& kernel, bool dilate, MorphScratch& scratch);

/// Kept buffers of closeZeroOr255 (no allocation once the largest image has been seen).
struct BitClosing
{
  BitImage a, b;
  MorphScratch scratch;
  std::size_t bytes() const;
};

/// dst (CV_8UC1, allocated at src's size) = cv::morphologyEx(src, MORPH_CLOSE, the kernel, BORDER_CONSTANT 0)
/// of a src (CV_8UC1) whose pixels are all 0 or 255, on bits; false, dst untouched, when some pixel is neither
/// (max and min of other values are not bit operations).
bool closeZeroOr255(const cv::Mat& src, cv::Mat& dst, const KernelRuns& kernel, BitClosing& work);
}  // namespace torso_tracker
