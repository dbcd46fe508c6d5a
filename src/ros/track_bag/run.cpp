#include "run.hpp"

#include "depth_input.hpp"
#include "output_bag.hpp"
#include "source.hpp"

#include <torso_tracker/ros/camera_front_end.hpp>
#include <torso_tracker/ros/depth_positions.hpp>
#include <torso_tracker/ros/feature_csv.hpp>
#include <torso_tracker/ros/frame_processor.hpp>
#include <torso_tracker/ros/parameters.hpp>

#include <cv_bridge/cv_bridge.h>
#include <ros/package.h>
#include <rosbag/bag.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <vector>

namespace torso_tracker
{
namespace track_bag
{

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

namespace
{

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
  torso_tracker::fillPositions(depth, st->depth->silhouette, k, &result->torso, &result->torsos, st->depth->position);
  out->write("/torso_markers", frame.receive_time,
             torso_tracker::torsoMarkers(result->torsos, frame.image->header.frame_id));
}

// One frame: (camera or depth: the front end, then) the tracker, and the outputs.
void processFrame(const Options& opt, const Frame& frame, torso_tracker::CameraFrontEnd* front_end,
                  torso_tracker::FrameProcessor* processor, rosbag::Bag* out, RunState* st)
{
  const sensor_msgs::Image* image = frame.image.get();
  sensor_msgs::Image silhouette;
  cv::Mat depth, colour;  // colour: the camera image (BGR), whose figures' colours keep identities apart
  if (st->depth || front_end)
  {
    const std::string error = st->depth ? st->depth->apply(frame.image, &depth, &silhouette) :
                                          front_end->apply(*frame.image, &silhouette, nullptr, &colour);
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
  torso_tracker::ProcessedFrame result = processor->process(*image, opt.debug, colour);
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
    const std::string why = source->emptyError();
    return fail(why.empty() ? "no frame of '" + opt.input + "' could be read" : why);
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
// config/camera_confidence_model.yaml, unless given; with --depth-topic, as depth_pipeline.launch, config/depth.yaml
// (the confidence model stays the default). Empty when not found.
std::string frontEndDefault(const Options& opt, const std::string& given, const std::string& camera_file,
                            const std::string& depth_file)
{
  const std::string file = opt.camera ? camera_file : !opt.depth_topic.empty() ? depth_file : std::string();
  if (file.empty() || !given.empty())
    return given;
  const std::string pkg = ros::package::getPath("torso_tracker");
  return !pkg.empty() && fileReadable(pkg + "/config/" + file) ? pkg + "/config/" + file : std::string();
}

// --params and --confidence-model (with --camera or --depth-topic: their defaults) into the processor; 0, or the exit status
// of the error (reported).
int configureProcessor(const Options& opt, torso_tracker::FrameProcessor* processor)
{
  torso_tracker::TorsoTrackerConfig config = torso_tracker::defaultConfig();
  const std::string params = frontEndDefault(opt, opt.params, "camera.yaml", "depth.yaml");
  const std::string confidence_model = frontEndDefault(opt, opt.confidence_model, "camera_confidence_model.yaml", "");
  if (!params.empty())
  {
    const std::string error = torso_tracker::loadConfigFile(params, &config);
    if (!error.empty())
      return usageFail(error);  // a bad --params file is a bad argument: exit 2 before any output
  }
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
  const std::string param_error = processor->setParams(pipeline_params);
  if (!param_error.empty())
    return fail("invalid parameters: " + param_error);
  return 0;
}

// --depth-topic: the bag's camera_info into *depth_input and on *st; 0, or the exit status of the error (reported).
int configureDepth(const Options& opt, InputKind kind, DepthInput* depth_input, RunState* st)
{
  if (opt.depth_topic.empty())
    return 0;
  if (kind != InputKind::Bag)
    return usageFail("--depth-topic needs a bag as --input");
  // The torso in 3-D: as depth_pipeline.launch, config/depth_position.yaml unless given (a bad file: exit 2).
  const std::string position = frontEndDefault(opt, opt.position_params, "", "depth_position.yaml");
  torso_tracker::TorsoPositionConfig config = torso_tracker::TorsoPositionConfig::__getDefault__();
  if (!position.empty())
  {
    const std::string bad = torso_tracker::loadPositionConfigFile(position, &config);
    if (!bad.empty())
      return usageFail(bad);
  }
  depth_input->position = torso_tracker::toTorsoPositionParams(config);
  const std::string error = depth_input->load(opt.input, opt.camera_info_topic);
  if (!error.empty())
    return fail(error);
  st->depth = depth_input;
  return 0;
}

}  // namespace

int run(const Options& opt)
{
  const InputKind kind = inputKind(opt.input);
  if (kind == InputKind::Missing)
    return fail("cannot read input '" + opt.input + "': no such file or folder");
  torso_tracker::FrameProcessor processor;
  if (const int status = configureProcessor(opt, &processor))
    return status;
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
  if (const int status = configureDepth(opt, kind, &depth_input, &st))
    return status;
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

}  // namespace track_bag
}  // namespace torso_tracker
