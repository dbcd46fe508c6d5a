// track_bag: runs the tracker over every image of a bag, a folder of PNGs or a video file, offline (no roscore),
// as fast as possible, and writes the results to a bag.
#include <torso_tracker/ros/camera_front_end.hpp>
#include <torso_tracker/ros/depth_positions.hpp>
#include <torso_tracker/depth_silhouette.hpp>
#include <torso_tracker/ros/feature_csv.hpp>
#include <torso_tracker/ros/frame_processor.hpp>
#include <torso_tracker/ros/parameters.hpp>
#include <torso_tracker/ros/track_bag_input.hpp>

#include <cv_bridge/cv_bridge.h>
#include <ros/package.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{

const char* const kUsage =
    "usage: rosrun torso_tracker track_bag --input IN --output OUT.bag [--topic /silhouette]\n"
    "                                      [--params F.yaml] [--debug] [--quiet]\n"
    "                                      [--fps 30] [--start 0] [--frame-id camera] [--max-frames N]\n"
    "                                      [--camera [--silhouette-params F.yaml] [--prime N]] [--keep-partial]\n"
    "                                      [--depth-topic T --camera-info-topic C]\n"
    "\n"
    "Runs the torso tracker (the same code as the nodelet) over every image of IN and writes /torso\n"
    "(torso_tracker/TorsoStamped, the primary figure) and /torsos (torso_tracker/TorsoArray, every tracked\n"
    "figure) to OUT.bag. IN is one of:\n"
    "  IN.bag      every sensor_msgs/Image on --topic; the outputs keep the input headers and receive times\n"
    "  DIR/        a folder of .png files, taken in name order (use zero-padded numbers: 0001.png, 0002.png)\n"
    "  VIDEO       a video file (.avi, .mp4, .mkv, .mov, ...) read with OpenCV's VideoCapture\n"
    "A bag is recognised by its content (#ROSBAG), a folder as a folder; anything else is opened as a video.\n"
    "PNG frames keep their channels (grey -> mono8, colour -> bgr8/bgra8, 16 bit grey -> mono16); video\n"
    "frames are converted to grey (mono8), so the threshold removes compression noise (in colour any\n"
    "non-zero pixel would count as figure).\n"
    "Frame i of a folder or video gets header.seq i, stamp START + i / FPS, frame_id --frame-id, and that\n"
    "stamp as receive time.\n"
    "\n"
    "Camera images (--camera): use it for an ordinary camera recording (a video, colour PNGs or a bag of\n"
    "sensor_msgs/Image from a camera, default topic /camera/image_raw) instead of silhouettes. Every frame\n"
    "goes through the camera front end first, the same background subtraction as the silhouette nodelet\n"
    "(launch/camera_pipeline.launch) with its parameters (--silhouette-params, default config/silhouette.yaml\n"
    "of the package), and its silhouette through the tracker. Video frames keep their colour. Offline, the\n"
    "first background is the per-pixel median of --prime N frames spread over the whole input (default: the\n"
    "file's init_frames, at least 60), so people in view from the first frame are found at once; --prime 0 starts the\n"
    "model as the nodelet does (from the first frames, online). Without --camera a video is read as grey and\n"
    "thresholded, which only suits silhouette videos.\n"
    "\n"
    "  --input IN        bag, folder of PNGs or video file to read\n"
    "  --output OUT.bag  bag to write (overwritten; only the outputs are written). It is written to a temporary\n"
    "                    file beside it (.OUT.bag.XXXXXX) and renamed when the run succeeds, so a failed run\n"
    "                    leaves no partial bag. It must be a regular file (not a device, FIFO or folder) and\n"
    "                    not one of the inputs (exit 2).\n"
    "  --keep-partial    after a failed run, keep what was written in OUT.bag\n"
    "  --topic T         image topic in IN.bag (default /silhouette; with --camera /camera/image_raw)\n"
    "  --params F.yaml   parameter file with the keys of config/default.yaml (default: the cfg defaults;\n"
    "                    with --camera config/camera.yaml, as camera_pipeline.launch)\n"
    "  --debug           also write /debug_image (bgr8); with --camera also /silhouette (mono8)\n"
    "  --camera          camera images: background subtraction before the tracker (see above)\n"
    "  --silhouette-params F.yaml  front end parameters (keys of config/silhouette.yaml)\n"
    "  --prime N         frames of the offline initial background (0..200; default init_frames of the file, at least 60;\n"
    "                    init_frames 0: none)\n"
    "  --max-frames N    stop after N frames (and prime from those only)\n"
    "  --fps F           frame rate of a folder or video (default 30; > 0); ignored for a bag. With --start,\n"
    "                    the last frame's stamp must stay within ROS time (< 4294967295 s), else exit 2\n"
    "  --start S         stamp of the first frame of a folder or video [s] (default 0)\n"
    "  --frame-id ID     header.frame_id of a folder's or video's frames (default camera)\n"
    "  --features F.csv  also write one CSV row per frame and figure: seq, stamp, track id, box, confidence,\n"
    "                    the thesis's area confidence and the confidence features (scripts/fit_confidence)\n"
    "  --confidence-model M.yaml  the calibrated-confidence model (default: config/confidence_model.yaml as built;\n"
    "                    with --camera config/camera_confidence_model.yaml, as camera_pipeline.launch)\n"
    "  --depth-topic T   depth images (16UC1 mm or 32FC1 m) on T of a bag: the depth front end (the\n"
    "                    torso_tracker/depth_silhouette nodelet's stage, cfg/DepthSilhouette.cfg defaults) makes\n"
    "                    the silhouettes, no other image topic is needed; /torso and /torsos then carry the torso\n"
    "                    centre in 3-D (position, size, has_position; metres, the depth image's optical frame),\n"
    "                    and /torso_markers the rviz boxes (visualization_msgs/MarkerArray)\n"
    "  --camera-info-topic C  the depth camera's sensor_msgs/CameraInfo in the same bag (nearest stamp, within\n"
    "                    50 ms); needed with --depth-topic\n"
    "  --quiet           no progress on stderr\n"
    "  --help            this text\n"
    "\n"
    "Progress goes to stderr (every 0.5 s), a summary to stdout.\n"
    "PNG files whose header gives more pixels than the size limit (8192 px a side, 25 Mpx) are skipped\n"
    "without being decoded.\n"
    "Exit status: 0 done, 1 bad input (file, folder, video, topic, type, a corrupted bag message) or output\n"
    "that cannot be written, 2 bad arguments (also: --output is an input, stamps out of range, a --params or\n"
    "--silhouette-params file with a bad entry: each is named with its value and range).\n"
    "\n"
    "Examples:\n"
    "  track_bag --input rosbag/demo.bag --output /tmp/out.bag --debug\n"
    "  track_bag --input frames/ --output /tmp/out.bag --fps 25\n"
    "  track_bag --input walk.mp4 --output /tmp/out.bag\n"
    "  track_bag --camera --input /usr/share/doc/opencv-doc/examples/data/vtest.avi --output /tmp/vtest.bag\n";

using namespace torso_tracker::track_bag;  // the inputs: Source, Frame, openBag / openFolder / openVideo

// fps, start, frame_id and camera: InputOptions.
struct Options : InputOptions
{
  std::string input, output, topic = "/silhouette", params, silhouette_params;
  std::string features, confidence_model;  // issue 14
  std::string depth_topic, camera_info_topic;  // issue 18
  bool fps_given = false, start_given = false, topic_given = false;
  bool debug = false, quiet = false, help = false, keep_partial = false;
  int prime = -1;         ///< -1: init_frames of the front end's parameters
  int64_t max_frames = -1;
};

// Parses a whole number in [lo, hi]; false for anything else.
bool parseCount(const std::string& text, int64_t lo, int64_t hi, int64_t* out)
{
  double v = 0.0;
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 12)
    return false;
  v = std::strtod(text.c_str(), nullptr);
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
    return false;
  *out = static_cast<int64_t>(v);
  return true;
}

// Parses a finite number; false for anything else ("", "abc", "1x", "nan", "inf").
bool parseNumber(const std::string& text, double* out)
{
  if (text.empty())
    return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == nullptr || *end != '\0' || !std::isfinite(v))
    return false;
  *out = v;
  return true;
}

// --fps, --start, --prime, --max-frames: an empty string or what is wrong with `text`.
std::string parseNumericOption(const std::string& arg, const std::string& text, Options* opt)
{
  if (arg == "--prime" || arg == "--max-frames")
  {
    int64_t v = 0;
    if (!parseCount(text, arg == "--prime" ? 0 : 1, arg == "--prime" ? 200 : 1000000000000LL, &v))
      return arg + (arg == "--prime" ? " needs a whole number in 0..200" : " needs a whole number >= 1") + ", not '" +
             text + "'";
    if (arg == "--prime")
      opt->prime = static_cast<int>(v);
    else
      opt->max_frames = v;
    return std::string();
  }
  double v = 0.0;
  if (!parseNumber(text, &v))
    return arg + " needs a number, not '" + text + "'";
  if (arg == "--fps")
  {
    if (v <= 0.0 || v > 1e6)
      return "--fps must be > 0 (and at most 1e6), not '" + text + "'";
    opt->fps = v;
    opt->fps_given = true;
    return std::string();
  }
  if (v < 0.0 || v > 4e9)
    return "--start must be between 0 and 4e9 seconds, not '" + text + "'";
  opt->start = v;
  opt->start_given = true;
  return std::string();
}

// Returns an empty string or what is wrong with the arguments.
std::string parseArgs(int argc, char** argv, Options* opt)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&](std::string* out) -> bool {
      if (i + 1 >= argc || std::strncmp(argv[i + 1], "--", 2) == 0)
        return false;
      *out = argv[++i];
      return true;
    };
    if (arg == "--help" || arg == "-h")
      opt->help = true;
    else if (arg == "--debug")
      opt->debug = true;
    else if (arg == "--quiet")
      opt->quiet = true;
    else if (arg == "--camera")
      opt->camera = true;
    else if (arg == "--keep-partial")
      opt->keep_partial = true;
    else if (arg == "--depth-topic" || arg == "--camera-info-topic")
    {
      if (!value(arg == "--depth-topic" ? &opt->depth_topic : &opt->camera_info_topic))
        return arg + " needs a value";
    }
    else if (arg == "--features" || arg == "--confidence-model")
    {
      if (!value(arg == "--features" ? &opt->features : &opt->confidence_model))
        return arg + " needs a value";
    }
    else if (arg == "--input" || arg == "--output" || arg == "--topic" || arg == "--params" || arg == "--frame-id" ||
             arg == "--silhouette-params")
    {
      std::string* target = arg == "--input" ? &opt->input :
                            arg == "--output" ? &opt->output :
                            arg == "--topic" ? &opt->topic :
                            arg == "--params" ? &opt->params :
                            arg == "--frame-id" ? &opt->frame_id : &opt->silhouette_params;
      if (!value(target))
        return arg + " needs a value";
      opt->topic_given = opt->topic_given || arg == "--topic";
    }
    else if (arg == "--prime" || arg == "--max-frames" || arg == "--fps" || arg == "--start")
    {
      // Negative numbers are values here, so read the next argument whatever it starts with.
      if (i + 1 >= argc)
        return arg + " needs a value";
      const std::string error = parseNumericOption(arg, argv[++i], opt);
      if (!error.empty())
        return error;
    }
    else
      return "unknown argument '" + arg + "'";
  }
  if (opt->help)
    return std::string();
  if (opt->input.empty())
    return "--input is required";
  if (opt->output.empty())
    return "--output is required";
  if (opt->topic.empty())
    return "--topic must not be empty";
  if (!opt->camera && (!opt->silhouette_params.empty() || opt->prime >= 0))
    return "--silhouette-params and --prime need --camera";
  if (opt->camera && !opt->topic_given)
    opt->topic = "/camera/image_raw";
  if (opt->depth_topic.empty() != opt->camera_info_topic.empty())
    return "--depth-topic and --camera-info-topic go together";
  if (!opt->depth_topic.empty())
  {
    if (opt->camera || opt->topic_given)
      return "--depth-topic replaces --camera and --topic";
    opt->topic = opt->depth_topic;
  }
  return std::string();
}

int fail(const std::string& message)
{
  std::cerr << "track_bag: error: " << message << std::endl;
  return 1;
}

// A bad argument or parameter file, found before anything was written.
int usageFail(const std::string& message)
{
  std::cerr << "track_bag: error: " << message << std::endl;
  return 2;
}

bool endsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}


enum class InputKind
{
  Bag,
  Folder,
  Video,
  Missing
};

InputKind inputKind(const std::string& path)
{
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st))
    return endsWith(lower(path), ".bag") ? InputKind::Bag : InputKind::Missing;
  if (std::filesystem::is_directory(st))
    return InputKind::Folder;
  if (endsWith(lower(path), ".bag"))
    return InputKind::Bag;
  std::ifstream f(path, std::ios::binary);
  char magic[8] = {0};
  f.read(magic, sizeof magic);
  return std::string(magic, static_cast<size_t>(std::max<std::streamsize>(f.gcount(), 0))) == "#ROSBAG " ?
             InputKind::Bag :
             InputKind::Video;
}

// Opens IN as a bag, folder or video; returns the error or an empty string.
std::string openSource(const Options& opt, InputKind kind, std::unique_ptr<Source>* source)
{
  if (kind == InputKind::Bag)
  {
    if (opt.fps_given || opt.start_given)
      std::cerr << "track_bag: warning: --fps and --start apply to folders and videos; a bag keeps its stamps"
                << std::endl;
    return openBag(opt.input, opt.topic, source);
  }
  if (kind == InputKind::Folder)
    return openFolder(opt.input, opt, source);
  return openVideo(opt.input, opt, source);
}

// The camera front end's parameters: --silhouette-params, else the package's config/silhouette.yaml.
std::string configureFrontEnd(const Options& opt, torso_tracker::CameraFrontEnd* front_end)
{
  std::string path = opt.silhouette_params;
  if (path.empty())
  {
    const std::string pkg = ros::package::getPath("torso_tracker");
    if (!pkg.empty() && fileReadable(pkg + "/config/silhouette.yaml"))
      path = pkg + "/config/silhouette.yaml";
    else
      std::cerr << "track_bag: warning: config/silhouette.yaml of torso_tracker not found (is the workspace "
                   "sourced?); using the cfg/Silhouette.cfg defaults" << std::endl;
  }
  return front_end->configure(path);
}

// Offline, more samples than the nodelet's live init_frames cost little and keep people who stand for a while out
// of the first background (vtest.avi 0-299: 20 samples left the ghost of a group at the lamp post; 60 do not).
constexpr int kOfflinePrimeFrames = 60;

int defaultPrime(const torso_tracker::CameraFrontEnd* front_end)
{
  if (!front_end || front_end->params().init_frames <= 0)
    return 0;  // init_frames 0: the model learns from the first frame, offline as live
  return std::max(front_end->params().init_frames, kOfflinePrimeFrames);
}

// Offline robust start: the per-pixel median of n frames spread evenly over the input (the first
// --max-frames of it), then back to the first frame. Returns an error or an empty string.
std::string primeFrontEnd(const Options& opt, Source* source, torso_tracker::CameraFrontEnd* front_end, int n)
{
  int64_t length = source->total();
  if (opt.max_frames > 0)
    length = length > 0 ? std::min(length, opt.max_frames) : opt.max_frames;
  if (length <= 0)
    length = static_cast<int64_t>(n) * std::max(1, front_end->params().init_stride);
  const int64_t step = std::max<int64_t>(1, length / n);
  std::vector<cv::Mat> samples;
  Frame frame;
  for (int64_t i = 0; i < length && static_cast<int>(samples.size()) < n; ++i)
  {
    if (i % step != 0)
    {
      if (!source->skip())
        break;
      continue;
    }
    cv::Mat image;
    if (!source->next(&frame))
      break;
    if (!frame.image || !torso_tracker::CameraFrontEnd::toImage(*frame.image, &image).empty())
      continue;
    if (!samples.empty() && (image.size() != samples.front().size() || image.type() != samples.front().type()))
      continue;  // a size change restarts the model anyway; prime on the first size
    samples.push_back(image.clone());
  }
  if (!source->rewind())
    return "cannot go back to the first frame of '" + opt.input + "' after priming the background";
  if (!samples.empty())
    front_end->prime(samples);
  return std::string();
}

// The output bag, written to a temporary file beside --output and renamed over it on success, so a failed run
// leaves no partial bag (--keep-partial: the partial bag is renamed to --output instead). rosbag::Bag's destructor
// closes the file and lets a write error escape (std::terminate), so a Bag whose close() failed is deliberately
// never destroyed (the process ends right after).
class OutputBag
{
public:
  OutputBag(const std::string& path, bool keep_partial) : path_(path), keep_partial_(keep_partial) {}
  OutputBag(const OutputBag&) = delete;
  OutputBag& operator=(const OutputBag&) = delete;
  ~OutputBag() { discard(); }

  // Returns an empty string or why the output cannot be written.
  std::string open()
  {
    struct stat st;
    if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      return "cannot write output bag '" + path_ + "': " +
             (S_ISDIR(st.st_mode) ? "it is a folder; give a bag file name" :
                                    "not a regular file (a device, FIFO or socket); give a bag file name");
    const std::filesystem::path out(path_);
    const std::string dir = out.has_parent_path() ? out.parent_path().string() : std::string(".");
    std::string name = dir + "/." + out.filename().string() + ".XXXXXX";
    const int fd = ::mkstemp(&name[0]);
    if (fd < 0)
      return "cannot write output bag '" + path_ + "': cannot create a file in '" + dir + "': " + std::strerror(errno);
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    ::close(fd);
    tmp_ = name;
    bag_ = new rosbag::Bag;
    try
    {
      bag_->open(tmp_, rosbag::bagmode::Write);
    }
    catch (const rosbag::BagException& e)
    {
      // The file header could not be written: close() would fail again, so the Bag is not destroyed.
      ::unlink(tmp_.c_str());
      tmp_.clear();
      bag_ = nullptr;
      return "cannot create output bag '" + path_ + "': " + e.what();
    }
    return std::string();
  }

  rosbag::Bag* bag() { return bag_; }

  // Closes the bag and renames it to --output; returns an empty string or the error.
  std::string commit()
  {
    try
    {
      bag_->close();
    }
    catch (const rosbag::BagException& e)
    {
      return writeError(e);
    }
    delete bag_;
    bag_ = nullptr;
    if (::rename(tmp_.c_str(), path_.c_str()) != 0)
      return "cannot rename '" + tmp_ + "' to '" + path_ + "': " + std::strerror(errno);
    tmp_.clear();
    return std::string();
  }

  // The error line of a failed write.
  std::string writeError(const rosbag::BagException& e) const
  {
    const int err = errno;
    return "cannot write output bag '" + path_ + "': " + e.what() + (err ? std::string(" (") + std::strerror(err) + ")" : "") +
           (keep_partial_ ? "; the partial bag is kept (--keep-partial)" : "; no output written");
  }

private:
  // After a failure: removes the temporary file, or with --keep-partial renames it to --output.
  void discard() noexcept
  {
    if (tmp_.empty())
      return;
    if (keep_partial_)
    {
      try
      {
        if (bag_)
          bag_->close();
        delete bag_;  // closed (or null): safe to destroy
      }
      catch (...)
      {
      }
      bag_ = nullptr;
      if (::rename(tmp_.c_str(), path_.c_str()) == 0)
        std::cerr << "track_bag: the partial output is kept in '" << path_ << "' (--keep-partial)" << std::endl;
    }
    else
      ::unlink(tmp_.c_str());
    tmp_.clear();
  }

  std::string path_, tmp_;
  bool keep_partial_;
  rosbag::Bag* bag_ = nullptr;  ///< owned; leaked after a failed close (see above)
};

// --output must not be --input nor (a folder) one of its files: the same device and inode, or the same real path.
std::string outputIsAnInput(const Options& opt, InputKind kind, const Source* source)
{
  struct stat out;
  if (::stat(opt.output.c_str(), &out) != 0)
    return std::string();  // does not exist yet: cannot be an input
  std::vector<std::string> inputs{opt.input};
  if (kind == InputKind::Folder)
  {
    const std::vector<std::string> files = source->inputFiles();
    inputs.insert(inputs.end(), files.begin(), files.end());
  }
  for (const std::string& in : inputs)
  {
    struct stat st;
    if (::stat(in.c_str(), &st) == 0 && st.st_dev == out.st_dev && st.st_ino == out.st_ino)
      return "--output '" + opt.output + "' is " + (in == opt.input ? "the input" : "the input file '" + in + "'") +
             "; the output must never be one of the inputs";
  }
  return std::string();
}

// Stamps of a folder or video of known length must stay within ROS time; an empty string or the error.
std::string stampsOutOfRange(const Options& opt, InputKind kind, const Source* source)
{
  if (kind == InputKind::Bag)
    return std::string();
  int64_t n = source->total();
  if (opt.max_frames > 0)
    n = n > 0 ? std::min(n, opt.max_frames) : opt.max_frames;
  if (n <= 0)
    return std::string();  // unknown length: checked frame by frame
  const double last = frameStamp(opt, static_cast<uint64_t>(n - 1));
  if (last <= kMaxStamp)
    return std::string();
  char text[256];
  std::snprintf(text, sizeof text,
                "--fps %g with --start %g gives frame %ld (of %ld) the stamp %.6g s, beyond ROS time's range "
                "(%.0f s)",
                opt.fps, opt.start, static_cast<long>(n - 1), static_cast<long>(n), last, kMaxStamp);
  return text;
}

// --depth-topic: the depth front end and the bag's camera_info messages (matched by nearest stamp).
struct DepthInput
{
  torso_tracker::DepthSilhouette model;
  std::vector<sensor_msgs::CameraInfoConstPtr> infos;  ///< in stamp order
  cv::Mat silhouette;
  uint64_t without_info = 0;

  // Reads every CameraInfo on `topic`; empty or the error.
  std::string load(const std::string& path, const std::string& topic)
  {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view)
      if (sensor_msgs::CameraInfoConstPtr info = m.instantiate<sensor_msgs::CameraInfo>())
        infos.push_back(info);
    if (infos.empty())
      return "no sensor_msgs/CameraInfo on '" + topic + "' in '" + path + "' (--camera-info-topic)";
    std::stable_sort(infos.begin(), infos.end(),
                     [](const auto& a, const auto& b) { return a->header.stamp < b->header.stamp; });
    return std::string();
  }

  // The camera_info nearest to `stamp` within 50 ms (approximate time), or null.
  const sensor_msgs::CameraInfo* nearest(const ros::Time& stamp) const
  {
    auto it = std::lower_bound(infos.begin(), infos.end(), stamp,
                               [](const auto& info, const ros::Time& t) { return info->header.stamp < t; });
    const sensor_msgs::CameraInfo* best = nullptr;
    double best_dt = 0.05;
    for (auto c : {it, it == infos.begin() ? infos.end() : it - 1})
      if (c != infos.end())
      {
        const double dt = std::fabs(((*c)->header.stamp - stamp).toSec());
        if (dt <= best_dt)
        {
          best_dt = dt;
          best = c->get();
        }
      }
    return best;
  }
};

struct RunState
{
  uint64_t time_resets = 0, unreadable = 0, entries = 0, front_end_dropped = 0;
  std::string first_error, first_unreadable;
  bool progress_shown = false;
  std::chrono::steady_clock::time_point t0, last_progress;
  torso_tracker::FeatureCsv* features = nullptr;  // --features
  DepthInput* depth = nullptr;                    // --depth-topic
};

void showProgress(const Options& opt, int64_t total, RunState* st)
{
  const auto now = std::chrono::steady_clock::now();
  if (opt.quiet || now - st->last_progress <= std::chrono::milliseconds(500))
    return;
  st->last_progress = now;
  const double elapsed = std::chrono::duration<double>(now - st->t0).count();
  const double rate = elapsed > 0 ? static_cast<double>(st->entries) / elapsed : 0.0;
  if (total > 0)
  {
    const double left =
        rate > 0 ? static_cast<double>(std::max<int64_t>(total - static_cast<int64_t>(st->entries), 0)) / rate : 0.0;
    std::fprintf(stderr, "\rtrack_bag: %lu/%ld frames (%.0f%%), %.0f fps, %.0f s left   ",
                 static_cast<unsigned long>(st->entries), static_cast<long>(total),
                 100.0 * static_cast<double>(st->entries) / static_cast<double>(total), rate, left);
  }
  else
    std::fprintf(stderr, "\rtrack_bag: %lu frames, %.0f fps   ", static_cast<unsigned long>(st->entries), rate);
  st->progress_shown = true;
}

// --depth-topic: the torso in 3-D on /torso and /torsos, and /torso_markers.
void writePositions(const Frame& frame, const cv::Mat& depth, RunState* st, torso_tracker::ProcessedFrame* result,
                    rosbag::Bag* out)
{
  const sensor_msgs::CameraInfo* info = st->depth->nearest(frame.image->header.stamp);
  torso_tracker::PinholeIntrinsics k;
  const std::string error = info ? torso_tracker::intrinsicsFromCameraInfo(*info, &k) : "no camera_info within 50 ms";
  if (!error.empty())
  {
    if (st->depth->without_info++ == 0)
      std::cerr << (st->progress_shown ? "\n" : "") << "track_bag: warning: frame " << frame.image->header.seq
                << ": " << error << "; no 3-D position" << std::endl;
    return;
  }
  torso_tracker::fillPositions(depth, st->depth->silhouette, k, &result->torso, &result->torsos);
  out->write("/torso_markers", frame.receive_time,
             torso_tracker::torsoMarkers(result->torsos, frame.image->header.frame_id));
}

// One frame: (camera: the front end, then) the tracker, and the outputs.
void processFrame(const Options& opt, const Frame& frame, torso_tracker::CameraFrontEnd* front_end,
                  torso_tracker::FrameProcessor* processor, rosbag::Bag* out, RunState* st)
{
  const sensor_msgs::Image* image = frame.image.get();
  sensor_msgs::Image silhouette;
  cv::Mat depth;
  if (st->depth)
  {
    std::string error = torso_tracker::depthImage(frame.image, &depth);
    if (error.empty())
    {
      try
      {
        st->depth->model.apply(depth, st->depth->silhouette);
      }
      catch (const std::exception& e)
      {
        error = e.what();
      }
    }
    if (!error.empty())
    {
      ++st->front_end_dropped;
      std::cerr << (st->progress_shown ? "\n" : "") << "track_bag: error: frame " << frame.image->header.seq
                << " dropped: " << error << std::endl;
      if (st->first_error.empty())
        st->first_error = error;
      return;
    }
    cv_bridge::CvImage(frame.image->header, sensor_msgs::image_encodings::MONO8, st->depth->silhouette)
        .toImageMsg(silhouette);
    image = &silhouette;
  }
  else if (front_end)
  {
    const std::string error = front_end->apply(*frame.image, &silhouette);
    if (!error.empty())
    {
      ++st->front_end_dropped;
      std::cerr << (st->progress_shown ? "\n" : "") << "track_bag: error: frame " << frame.image->header.seq
                << " dropped: " << error << std::endl;
      if (st->first_error.empty())
        st->first_error = error;
      return;
    }
    image = &silhouette;
  }
  torso_tracker::ProcessedFrame result = processor->process(*image, opt.debug);
  if (result.time_reset)
  {
    ++st->time_resets;
    std::cerr << "\ntrack_bag: warning: time went backwards at frame " << processor->counters().in
              << ": tracker reset" << std::endl;
  }
  if (!result.ok)
  {
    if (st->first_error.empty())
      st->first_error = result.error;
    return;
  }
  if (st->depth)
    writePositions(frame, depth, st, &result, out);
  out->write("/torso", frame.receive_time, result.torso);
  if (st->features)
    st->features->write(image->header.seq, image->header.stamp.toSec(), result);
  out->write("/torsos", frame.receive_time, result.torsos);
  if (opt.debug && (front_end || st->depth))
    out->write("/silhouette", frame.receive_time, silhouette);
  if (opt.debug && !result.debug.empty())
    out->write("/debug_image", frame.receive_time,
               *cv_bridge::CvImage(image->header, "bgr8", result.debug).toImageMsg());
}

// "VmRSS N kB (peak VmHWM M kB)" of this process now, from /proc/self/status (issue 19: the high-water mark).
std::string residentMemory()
{
  std::ifstream f("/proc/self/status");
  std::string line, rss = "?", hwm = "?";
  while (std::getline(f, line))
  {
    if (line.rfind("VmRSS:", 0) == 0)
      rss = line.substr(line.find_first_not_of(" \t", 6));
    else if (line.rfind("VmHWM:", 0) == 0)
      hwm = line.substr(line.find_first_not_of(" \t", 6));
  }
  return "VmRSS " + rss + " (peak VmHWM " + hwm + ")";
}

int summarise(const Options& opt, InputKind kind, Source* source, const torso_tracker::FrameProcessor& processor,
              const RunState& st)
{
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - st.t0).count();
  const torso_tracker::FrameCounters& c = processor.counters();
  const uint64_t in = c.in + st.front_end_dropped, dropped = c.dropped + st.front_end_dropped;
  std::printf("track_bag: %s -> %s (%s%s)\n", opt.input.c_str(), opt.output.c_str(), source->describe().c_str(),
              opt.camera ? ", camera front end" : !opt.depth_topic.empty() ? ", depth front end" : "");
  std::printf("  frames in:       %lu\n", static_cast<unsigned long>(in));
  std::printf("  frames out:      %lu (%lu with a torso)\n", static_cast<unsigned long>(c.out),
              static_cast<unsigned long>(c.with_torso));
  std::printf("  tracks:          %lu (figures given an id on /torsos)\n", static_cast<unsigned long>(c.tracks));
  std::printf("  frames dropped:  %lu%s%s\n", static_cast<unsigned long>(dropped),
              st.first_error.empty() ? "" : ", first: ", st.first_error.c_str());
  if (kind == InputKind::Folder)
    std::printf("  unreadable:      %lu%s%s\n", static_cast<unsigned long>(st.unreadable),
                st.first_unreadable.empty() ? "" : ", first: ", st.first_unreadable.c_str());
  std::printf("  mean confidence: %.3f\n", c.meanConfidence());
  std::printf("  time resets:     %lu\n", static_cast<unsigned long>(st.time_resets));
  std::printf("  fps:             %.1f (%.2f s)\n", seconds > 0 ? static_cast<double>(in) / seconds : 0.0, seconds);
  std::printf("  memory:          %s\n", residentMemory().c_str());
  if (in == 0)
  {
    if (kind == InputKind::Bag)
      return fail(source->emptyError());
    return fail("no frame of '" + opt.input + "' could be read");
  }
  return 0;
}

void loop(const Options& opt, Source* source, torso_tracker::CameraFrontEnd* front_end,
          torso_tracker::FrameProcessor* processor, rosbag::Bag* out, RunState* st)
{
  const int64_t total = opt.max_frames > 0 && source->total() > 0 ? std::min(source->total(), opt.max_frames) :
                                                                     source->total();
  Frame frame;
  while ((opt.max_frames < 0 || static_cast<int64_t>(st->entries) < opt.max_frames) && source->next(&frame))
  {
    ++st->entries;
    if (!frame.skipped.empty())
    {
      if (st->unreadable++ == 0)
        st->first_unreadable = frame.skipped;
      std::cerr << (st->progress_shown ? "\n" : "") << "track_bag: warning: skipped: " << frame.skipped << std::endl;
      continue;
    }
    processFrame(opt, frame, front_end, processor, out, st);
    showProgress(opt, total, st);
  }
}

// With --camera, what camera_pipeline.launch loads: the package's config/camera.yaml (tracker parameters) and
// config/camera_confidence_model.yaml, unless given; empty when not found.
std::string cameraDefault(const Options& opt, const std::string& given, const std::string& file)
{
  if (!opt.camera || !given.empty())
    return given;
  const std::string pkg = ros::package::getPath("torso_tracker");
  return !pkg.empty() && fileReadable(pkg + "/config/" + file) ? pkg + "/config/" + file : std::string();
}

int run(const Options& opt)
{
  const InputKind kind = inputKind(opt.input);
  if (kind == InputKind::Missing)
    return fail("cannot read input '" + opt.input + "': no such file or folder");
  torso_tracker::TorsoTrackerConfig config = torso_tracker::defaultConfig();
  const std::string params = cameraDefault(opt, opt.params, "camera.yaml");
  const std::string confidence_model = cameraDefault(opt, opt.confidence_model, "camera_confidence_model.yaml");
  if (!params.empty())
  {
    const std::string error = torso_tracker::loadConfigFile(params, &config);
    if (!error.empty())
      return usageFail(error);  // a bad --params file is a bad argument: exit 2 before any output
  }
  torso_tracker::FrameProcessor processor;
  torso_tracker::PipelineParams pipeline_params = torso_tracker::toPipelineParams(config);
  if (confidence_model.empty() && !torso_tracker::defaultConfidenceModelError().empty())
    std::cerr << "track_bag: warning: " << torso_tracker::defaultConfidenceModelError()
              << "; publishing the thesis's area confidence" << std::endl;
  if (!confidence_model.empty())
  {
    const std::string error = torso_tracker::loadConfidenceModel(confidence_model, &pipeline_params.confidence_model);
    if (!error.empty())
      return fail(error);
  }
  const std::string param_error = processor.setParams(pipeline_params);
  if (!param_error.empty())
    return fail("invalid parameters: " + param_error);
  std::unique_ptr<torso_tracker::CameraFrontEnd> front_end;
  if (opt.camera)
  {
    front_end = std::make_unique<torso_tracker::CameraFrontEnd>();
    const std::string error = configureFrontEnd(opt, front_end.get());
    if (!error.empty())
      return usageFail(error);
  }

  // Open and check the input before creating the output, so a mistake leaves nothing behind.
  std::unique_ptr<Source> source;
  const std::string open_error = openSource(opt, kind, &source);
  if (!open_error.empty())
    return fail(open_error);
  for (const std::string& error : {outputIsAnInput(opt, kind, source.get()), stampsOutOfRange(opt, kind, source.get())})
    if (!error.empty())
    {
      std::cerr << "track_bag: error: " << error << std::endl;
      return 2;
    }

  torso_tracker::FeatureCsv features;
  if (!opt.features.empty())
  {
    const std::string error = features.open(opt.features);
    if (!error.empty())
      return fail(error);
    processor.setRecordFeatures(true);
  }

  OutputBag out(opt.output, opt.keep_partial);
  const std::string out_error = out.open();
  if (!out_error.empty())
    return fail(out_error);
  RunState st;
  st.features = features.isOpen() ? &features : nullptr;
  DepthInput depth_input;
  if (!opt.depth_topic.empty())
  {
    if (kind != InputKind::Bag)
      return usageFail("--depth-topic needs a bag as --input");
    const std::string error = depth_input.load(opt.input, opt.camera_info_topic);
    if (!error.empty())
      return fail(error);
    st.depth = &depth_input;
  }
  st.t0 = st.last_progress = std::chrono::steady_clock::now();
  const int prime = opt.prime >= 0 ? opt.prime : defaultPrime(front_end.get());
  if (front_end && prime > 0)
  {
    const std::string error = primeFrontEnd(opt, source.get(), front_end.get(), prime);
    if (!error.empty())
      return fail(error);
  }
  try
  {
    errno = 0;
    loop(opt, source.get(), front_end.get(), &processor, out.bag(), &st);
  }
  catch (const rosbag::BagException& e)
  {
    // Reading a bag throws std::runtime_error (see BagSource::next); a BagException here is the output's.
    return fail((st.progress_shown ? "\n" : "") + out.writeError(e));
  }
  const std::string commit_error = out.commit();
  if (!commit_error.empty())
    return fail(commit_error);
  if (st.progress_shown)
    std::fprintf(stderr, "\n");
  return summarise(opt, kind, source.get(), processor, st);
}

}  // namespace

int main(int argc, char** argv)
{
  Options opt;
  const std::string arg_error = parseArgs(argc, argv, &opt);
  if (!arg_error.empty())
  {
    std::cerr << "track_bag: error: " << arg_error << "\n\n" << kUsage;
    return 2;
  }
  if (opt.help)
  {
    std::cout << kUsage;
    return 0;
  }
  try
  {
    ros::Time::init();
    return run(opt);
  }
  catch (const rosbag::BagException& e)
  {
    return fail(std::string("bag error: ") + e.what());
  }
  catch (const std::exception& e)
  {
    return fail(e.what());
  }
}
