#include "options.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

namespace torso_tracker
{
namespace track_bag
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
    "first background is made per pixel from --prime N frames spread over the whole input (default: the file's\n"
    "init_frames, at least 60): the median of the largest group of them that agree there, so people in view from\n"
    "the first frame are found at once and a place where people stand in most of them is not; --prime 0 starts the\n"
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
    "                    with --camera config/camera.yaml, as camera_pipeline.launch; with --depth-topic\n"
    "                    config/depth.yaml, as depth_pipeline.launch)\n"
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
    "  --position-params F.yaml  the torso in 3-D's parameters (keys of cfg/TorsoPosition.cfg; default\n"
    "                    config/depth_position.yaml, as depth_pipeline.launch); needs --depth-topic\n"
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

// Parses a whole number in [lo, hi]; false for anything else.
namespace
{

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

}  // namespace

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
    else if (arg == "--depth-topic" || arg == "--camera-info-topic" || arg == "--position-params")
    {
      if (!value(arg == "--depth-topic"         ? &opt->depth_topic :
                 arg == "--camera-info-topic" ? &opt->camera_info_topic : &opt->position_params))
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
  if (opt->depth_topic.empty() && !opt->position_params.empty())
    return "--position-params needs --depth-topic";
  if (!opt->depth_topic.empty())
  {
    if (opt->camera || opt->topic_given)
      return "--depth-topic replaces --camera and --topic";
    opt->topic = opt->depth_topic;
  }
  return std::string();
}

}  // namespace track_bag
}  // namespace torso_tracker
