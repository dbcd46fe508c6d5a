// track_bag: runs the tracker over every image of a bag, offline (no roscore), as fast as possible.
#include <torso_tracker/ros/frame_processor.hpp>
#include <torso_tracker/ros/parameters.hpp>

#include <cv_bridge/cv_bridge.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <set>
#include <string>

namespace
{

const char* const kUsage =
    "usage: rosrun torso_tracker track_bag --input IN.bag --output OUT.bag [--topic /silhouette]\n"
    "                                      [--params F.yaml] [--debug] [--quiet]\n"
    "\n"
    "Runs the torso tracker (the same code as the nodelet) over every sensor_msgs/Image on --topic of IN.bag\n"
    "and writes /torso (torso_tracker/TorsoStamped) to OUT.bag, with the input headers and receive times.\n"
    "\n"
    "  --input IN.bag    bag to read\n"
    "  --output OUT.bag  bag to write (overwritten; only the outputs are written)\n"
    "  --topic T         image topic in IN.bag (default /silhouette)\n"
    "  --params F.yaml   parameter file with the keys of config/default.yaml (default: the cfg defaults)\n"
    "  --debug           also write /debug_image (bgr8)\n"
    "  --quiet           no progress on stderr\n"
    "  --help            this text\n"
    "\n"
    "Exit status: 0 done, 1 bad input (file, topic, type, parameters), 2 bad arguments.\n";

struct Options
{
  std::string input, output, topic = "/silhouette", params;
  bool debug = false, quiet = false, help = false;
};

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
    else if (arg == "--input" || arg == "--output" || arg == "--topic" || arg == "--params")
    {
      std::string* target = arg == "--input" ? &opt->input :
                            arg == "--output" ? &opt->output :
                            arg == "--topic" ? &opt->topic : &opt->params;
      if (!value(target))
        return arg + " needs a value";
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
  return std::string();
}

bool fileReadable(const std::string& path)
{
  std::ifstream f(path);
  return f.good();
}

int fail(const std::string& message)
{
  std::cerr << "track_bag: error: " << message << std::endl;
  return 1;
}

int run(const Options& opt)
{
  using torso_tracker::FrameProcessor;
  if (!fileReadable(opt.input))
    return fail("cannot read input bag '" + opt.input + "': no such file or not readable");
  torso_tracker::TorsoTrackerConfig config = torso_tracker::defaultConfig();
  if (!opt.params.empty())
  {
    const std::string error = torso_tracker::loadConfigFile(opt.params, &config);
    if (!error.empty())
      return fail(error);
  }
  FrameProcessor processor;
  const std::string param_error = processor.setParams(torso_tracker::toPipelineParams(config));
  if (!param_error.empty())
    return fail("invalid parameters: " + param_error);

  rosbag::Bag in;
  try
  {
    in.open(opt.input, rosbag::bagmode::Read);
  }
  catch (const rosbag::BagException& e)
  {
    return fail("cannot open input bag '" + opt.input + "': " + e.what());
  }

  // Check topic and type before creating the output, so a mistake leaves nothing behind.
  std::set<std::string> topics;
  std::string datatype;
  {
    rosbag::View all(in);
    for (const rosbag::ConnectionInfo* c : all.getConnections())
    {
      topics.insert(c->topic);
      if (c->topic == opt.topic)
        datatype = c->datatype;
    }
  }
  if (topics.count(opt.topic) == 0)
  {
    std::string list;
    for (const std::string& t : topics)
      list += (list.empty() ? "" : ", ") + t;
    return fail("topic '" + opt.topic + "' is not in '" + opt.input + "' (topics: " +
                (list.empty() ? "none" : list) + "); choose one with --topic");
  }
  if (datatype != "sensor_msgs/Image")
    return fail("topic '" + opt.topic + "' has type " + datatype + ", expected sensor_msgs/Image");
  if (opt.output == opt.input)
    return fail("--output must differ from --input");

  rosbag::Bag out;
  try
  {
    out.open(opt.output, rosbag::bagmode::Write);
  }
  catch (const rosbag::BagException& e)
  {
    return fail("cannot create output bag '" + opt.output + "': " + e.what());
  }

  rosbag::View view(in, rosbag::TopicQuery(opt.topic));
  const uint32_t total = view.size();
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  uint64_t time_resets = 0;
  std::string first_error;
  bool progress_shown = false;
  for (const rosbag::MessageInstance& m : view)
  {
    sensor_msgs::ImageConstPtr image = m.instantiate<sensor_msgs::Image>();
    if (!image)
      return fail("a message on '" + opt.topic + "' is not a sensor_msgs/Image");
    torso_tracker::ProcessedFrame frame = processor.process(*image, opt.debug);
    if (frame.time_reset)
    {
      ++time_resets;
      std::cerr << "\ntrack_bag: warning: time went backwards at frame " << processor.counters().in
                << ": tracker reset" << std::endl;
    }
    if (!frame.ok)
    {
      if (first_error.empty())
        first_error = frame.error;
      continue;
    }
    out.write("/torso", m.getTime(), frame.torso);
    if (opt.debug && !frame.debug.empty())
      out.write("/debug_image", m.getTime(), *cv_bridge::CvImage(image->header, "bgr8", frame.debug).toImageMsg());

    const auto now = std::chrono::steady_clock::now();
    if (!opt.quiet && now - last_progress > std::chrono::milliseconds(500))
    {
      last_progress = now;
      const uint64_t done = processor.counters().in;
      std::fprintf(stderr, "\rtrack_bag: %lu/%u frames (%.0f%%)", static_cast<unsigned long>(done), total,
                   100.0 * static_cast<double>(done) / std::max<uint32_t>(total, 1));
      progress_shown = true;
    }
  }
  out.close();
  in.close();
  if (progress_shown)
    std::fprintf(stderr, "\n");

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const torso_tracker::FrameCounters& c = processor.counters();
  std::printf("track_bag: %s -> %s (topic %s)\n", opt.input.c_str(), opt.output.c_str(), opt.topic.c_str());
  std::printf("  frames in:       %lu\n", static_cast<unsigned long>(c.in));
  std::printf("  frames out:      %lu (%lu with a torso)\n", static_cast<unsigned long>(c.out),
              static_cast<unsigned long>(c.with_torso));
  std::printf("  frames dropped:  %lu%s%s\n", static_cast<unsigned long>(c.dropped), first_error.empty() ? "" : ", first: ",
              first_error.c_str());
  std::printf("  mean confidence: %.3f\n", c.meanConfidence());
  std::printf("  time resets:     %lu\n", static_cast<unsigned long>(time_resets));
  std::printf("  fps:             %.1f (%.2f s)\n", seconds > 0 ? static_cast<double>(c.in) / seconds : 0.0, seconds);
  if (c.in == 0)
    return fail("topic '" + opt.topic + "' has no messages");
  return 0;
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
