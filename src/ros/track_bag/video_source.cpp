#include "source.hpp"

#include "png_header.hpp"

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>

namespace torso_tracker
{
namespace track_bag
{
namespace
{

class VideoSource : public Source
{
public:
  explicit VideoSource(const Options& opt) : opt_(opt) {}

  std::string open(const std::string& path)
  {
    path_ = path;
    if (!fileReadable(path))
      return "cannot read input '" + path + "': no such file or not readable";
    try
    {
      cap_.open(path);
    }
    catch (const cv::Exception& e)
    {
      return "cannot open '" + path + "' as a video: " + e.what();
    }
    if (!cap_.isOpened())
      return "cannot open '" + path + "' as a video (not a bag, not a folder, and OpenCV's VideoCapture cannot "
             "decode it)";
    const double n = cap_.get(cv::CAP_PROP_FRAME_COUNT);
    total_ = n > 0 && std::isfinite(n) ? static_cast<int64_t>(n) : -1;
    // Check that a frame decodes before an output is created.
    if (!readFrame(&first_))
      return "video '" + path + "' has no frame that can be decoded";
    have_first_ = true;
    return std::string();
  }

  bool next(Frame* frame) override
  {
    cv::Mat bgr;
    if (have_first_)
    {
      bgr = first_;
      first_.release();
      have_first_ = false;
    }
    else if (!readFrame(&bgr))
      return false;
    const std_msgs::Header header = syntheticHeader(opt_, index_++, &frame->receive_time);
    // A video's header may claim any size (fuzz_track_bag_video: a 32x23832 MJPEG frame): beyond the limit it is
    // skipped with the reason, as a PNG is.
    frame->skipped = beyondSizeLimit("frame " + std::to_string(index_ - 1) + " is " + std::to_string(bgr.cols) + "x" +
                                         std::to_string(bgr.rows),
                                     static_cast<uint64_t>(bgr.cols), static_cast<uint64_t>(bgr.rows));
    if (!frame->skipped.empty())
    {
      frame->skipped += "; not tracked";
      frame->image.reset();
      return true;
    }
    if (opt_.camera && bgr.depth() == CV_8U && (bgr.channels() == 3 || bgr.channels() == 1))
    {
      const char* encoding = bgr.channels() == 3 ? sensor_msgs::image_encodings::BGR8.c_str() :
                                                   sensor_msgs::image_encodings::MONO8.c_str();
      frame->image = cv_bridge::CvImage(header, encoding, bgr).toImageMsg();
      return true;
    }
    cv::Mat grey;
    if (bgr.channels() == 1)
      grey = bgr;
    else
      cv::cvtColor(bgr, grey, bgr.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    if (grey.depth() != CV_8U)
      grey.convertTo(grey, CV_8U, grey.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
    frame->skipped.clear();
    frame->image = cv_bridge::CvImage(header, sensor_msgs::image_encodings::MONO8, grey).toImageMsg();
    return true;
  }

  int64_t total() const override { return total_; }
  std::string describe() const override
  {
    char text[64];
    std::snprintf(text, sizeof text, "video, %g fps stamps%s", opt_.fps, opt_.camera ? ", colour" : "");
    return text;
  }
  bool skip() override
  {
    if (have_first_)
    {
      first_.release();
      have_first_ = false;
      ++index_;
      return true;
    }
    try
    {
      if (!cap_.grab())
        return false;
    }
    catch (const cv::Exception&)
    {
      return false;
    }
    ++index_;
    return true;
  }

  bool rewind() override
  {
    cap_.release();
    first_.release();
    have_first_ = false;
    index_ = 0;
    try
    {
      return cap_.open(path_) && cap_.isOpened();
    }
    catch (const cv::Exception&)
    {
      return false;
    }
  }

private:
  bool readFrame(cv::Mat* out)
  {
    try
    {
      return cap_.read(*out) && !out->empty();
    }
    catch (const cv::Exception&)
    {
      return false;
    }
  }

  const Options opt_;  // a copy: a fuzzer's options need not outlive the source
  std::string path_;
  cv::VideoCapture cap_;
  int64_t total_ = -1;
  cv::Mat first_;
  bool have_first_ = false;
  uint64_t index_ = 0;
};

}  // namespace

std::unique_ptr<Source> openVideoSource(const Options& opt, const std::string& path, std::string* error)
{
  auto video = std::make_unique<VideoSource>(opt);
  *error = video->open(path);
  return video;
}

}  // namespace track_bag
}  // namespace torso_tracker
