#include "source.hpp"

#include "png_header.hpp"

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>

namespace torso_tracker
{
namespace track_bag
{
void readPng(const std::string& file, const std_msgs::Header& header, Frame* frame)
{
  frame->image.reset();
  frame->skipped.clear();
  frame->skipped = pngNotDecodable(file);
  if (!frame->skipped.empty())
    return;
  cv::Mat img;
  try
  {
    img = cv::imread(file, cv::IMREAD_UNCHANGED);
  }
  catch (const cv::Exception& e)
  {
    frame->skipped = "cannot decode '" + file + "': " + e.what();
    return;
  }
  if (img.empty())
  {
    frame->skipped = "cannot read '" + file + "' (truncated or unreadable)";
    return;
  }
  std::string encoding;
  if (img.depth() == CV_8U && img.channels() == 1)
    encoding = sensor_msgs::image_encodings::MONO8;
  else if (img.depth() == CV_8U && img.channels() == 3)
    encoding = sensor_msgs::image_encodings::BGR8;
  else if (img.depth() == CV_8U && img.channels() == 4)
    encoding = sensor_msgs::image_encodings::BGRA8;
  else if (img.depth() == CV_16U && img.channels() == 1)
    encoding = sensor_msgs::image_encodings::MONO16;
  else if (img.depth() == CV_16U)
  {
    // 16-bit colour: to 8-bit grey, as the nodelet has no 16-bit colour input.
    cv::Mat grey;
    cv::cvtColor(img, grey, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    grey.convertTo(img, CV_8U, 1.0 / 257.0);
    encoding = sensor_msgs::image_encodings::MONO8;
  }
  else
  {
    frame->skipped = "'" + file + "' has an unsupported layout (" + std::to_string(img.channels()) +
                     " channels, depth " + std::to_string(img.depth()) + ")";
    return;
  }
  frame->image = cv_bridge::CvImage(header, encoding, img).toImageMsg();
}

namespace
{

class FolderSource : public Source
{
public:
  explicit FolderSource(const Options& opt) : opt_(opt) {}

  std::string open(const std::string& dir)
  {
    dir_ = dir;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    {
      const std::filesystem::path& p = it->path();
      std::error_code type_ec;
      if (lower(p.extension().string()) == ".png" && std::filesystem::is_regular_file(p, type_ec))
        files_.push_back(p.string());
      else
        ++ignored_;
    }
    if (ec)
      return "cannot list folder '" + dir + "': " + ec.message();
    if (files_.empty())
      return "folder '" + dir + "' has no .png files" +
             (ignored_ ? " (" + std::to_string(ignored_) + " other entries)" : std::string());
    std::sort(files_.begin(), files_.end());
    return std::string();
  }

  bool next(Frame* frame) override
  {
    if (index_ >= files_.size())
      return false;
    const std::string& file = files_[index_];
    const std_msgs::Header header = syntheticHeader(opt_, index_, &frame->receive_time);
    ++index_;
    readPng(file, header, frame);
    return true;
  }

  int64_t total() const override { return static_cast<int64_t>(files_.size()); }
  std::vector<std::string> inputFiles() const override { return files_; }
  bool rewind() override
  {
    index_ = 0;
    return true;
  }
  std::string describe() const override
  {
    char fps[32];
    std::snprintf(fps, sizeof fps, "%g", opt_.fps);
    return "folder, " + std::to_string(files_.size()) + " PNG files" +
           (ignored_ ? ", " + std::to_string(ignored_) + " other entries ignored" : std::string()) + ", " + fps +
           " fps";
  }

private:
  const Options opt_;  // a copy: a fuzzer's options need not outlive the source
  std::string dir_;
  std::vector<std::string> files_;
  size_t ignored_ = 0;
  size_t index_ = 0;
};

}  // namespace

std::unique_ptr<Source> openFolderSource(const Options& opt, const std::string& dir, std::string* error)
{
  auto folder = std::make_unique<FolderSource>(opt);
  *error = folder->open(dir);
  return folder;
}

}  // namespace track_bag
}  // namespace torso_tracker
