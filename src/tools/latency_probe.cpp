// latency_probe: hosts the torso_tracker nodelet and a frame source in ONE process (nodelet::Loader is the
// manager, messages pass intra-process as shared pointers, as between nodelets of one manager), publishes
// mono8 silhouettes at a fixed rate and times publish -> received TorsoStamped (matched by header stamp).
//
//   rosrun torso_tracker latency_probe --rate 30 --seconds 20 [--debug] [--width 320 --height 240]
//                                      [--queue-size 1] [--json OUT.json] [--depth]
//
// --depth: the depth pipeline instead (launch/depth_pipeline.launch's nodelets in the one process):
// 16UC1 depth frames (bench/depth_frames.hpp: a wall at 4 m, the stick figure at 2.5 m; the first 60 frames
// the empty room, so the background is learnt) -> torso_tracker/depth_silhouette -> torso_tracker ->
// torso_position (with a camera_info per frame). Latency: publish -> TorsoStamped on torso (silhouette and
// tracker) and, reported beside it, -> torso_3d (after the approximate-time synchroniser and the 3-D stage).
//
// Prints sent / answered / dropped, latency p50/p90/p99/max [ms], the answered rate, and the process's RSS
// at the start and end of the timed run (a growing queue would show as growing RSS and latency).
// Needs a running roscore (ROS_MASTER_URI). Numbers are printed, nothing is asserted.
#include <torso_tracker/ros/msgs.hpp>

#include "depth_frames.hpp"
#include "stick_figure.hpp"

#include <nodelet/loader.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

namespace
{
struct Options
{
  double rate = 30.0, seconds = 10.0, warmup = 1.0;
  int width = 320, height = 240, queue_size = 1;
  bool debug = false, depth = false;
  std::string json;
};

constexpr int kEmptyRoomFrames = 60;  // --depth: the background is learnt from the first 40 (20 x stride 2)

// The nodelets under test in `loader` (this process is the manager); false if one cannot be loaded. A
// nodelet's topics resolve in its parent namespace `ns`, so remappings name /ns/<topic>.
bool loadNodelets(nodelet::Loader& loader, const Options& o, const std::string& ns)
{
  nodelet::M_string remap;
  if (o.depth)
    remap[ns + "/image"] = ns + "/silhouette";  // the tracker reads depth_silhouette's output
  bool ok = loader.load(ns + "/torso_tracker", "torso_tracker/torso_tracker", remap, nodelet::V_string());
  if (o.depth)
  {
    ok = ok && loader.load(ns + "/depth_silhouette", "torso_tracker/depth_silhouette", nodelet::M_string(),
                           nodelet::V_string());  // image -> silhouette
    remap.clear();
    remap[ns + "/depth"] = ns + "/image";
    ok = ok && loader.load(ns + "/torso_position", "torso_tracker/torso_position", remap, nodelet::V_string());
  }
  return ok;
}

// The frame source: mono8 silhouettes, or (--depth) 16UC1 depth with the empty room first.
std::vector<cv::Mat> makeFrames(const Options& o)
{
  const cv::Size size(o.width, o.height);
  std::vector<cv::Mat> frames;
  if (o.depth)
  {
    const std::vector<cv::Mat> room = torso_tracker::bench::depthFrames(size, 4, false, false);
    for (int i = 0; i < kEmptyRoomFrames; ++i)
      frames.push_back(room[i % room.size()]);
    for (const cv::Mat& f : torso_tracker::bench::depthFrames(size, 32))
      frames.push_back(f);
    return frames;
  }
  // 64 steps of a figure walking back and forth.
  for (int i = 0; i < 64; ++i)
    frames.push_back(torso_tracker::bench::stickFigure(size, (i < 32 ? i : 64 - i) - 16));
  return frames;
}

// Frame `index` of `frames` as a message (the empty room of --depth only once, then the figure cycles).
sensor_msgs::ImagePtr frameMessage(const std::vector<cv::Mat>& frames, uint64_t index, bool depth, uint64_t stamp_ns)
{
  size_t k = static_cast<size_t>(index % frames.size());
  if (depth && index >= frames.size())
    k = kEmptyRoomFrames + static_cast<size_t>((index - kEmptyRoomFrames) % (frames.size() - kEmptyRoomFrames));
  const cv::Mat& f = frames[k];
  sensor_msgs::ImagePtr img = boost::make_shared<sensor_msgs::Image>();
  img->header.frame_id = depth ? "camera_depth_optical_frame" : "camera";
  img->header.stamp.fromNSec(stamp_ns);
  img->height = static_cast<uint32_t>(f.rows);
  img->width = static_cast<uint32_t>(f.cols);
  img->encoding = depth ? sensor_msgs::image_encodings::TYPE_16UC1 : sensor_msgs::image_encodings::MONO8;
  img->step = static_cast<uint32_t>(f.cols * f.elemSize());
  img->data.assign(f.data, f.data + f.total() * f.elemSize());
  return img;
}

// A pinhole camera_info for a depth image (62 degrees vertical field, as scripts/generate_depth_bag.py).
sensor_msgs::CameraInfoPtr cameraInfo(const sensor_msgs::Image& img)
{
  sensor_msgs::CameraInfoPtr info = boost::make_shared<sensor_msgs::CameraInfo>();
  info->header = img.header;
  info->width = img.width;
  info->height = img.height;
  const double f = 0.5 * img.height / std::tan(0.5 * 62.0 * M_PI / 180.0);
  info->distortion_model = "plumb_bob";
  info->D.assign(5, 0.0);
  info->K = {f, 0, 0.5 * img.width, 0, f, 0.5 * img.height, 0, 0, 1};
  info->R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info->P = {f, 0, 0.5 * img.width, 0, 0, f, 0.5 * img.height, 0, 0, 0, 1, 0};
  return info;
}


long rssKb()
{
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0)
      return std::atol(line.c_str() + 6);
  return -1;
}

double pct(std::vector<double> v, double q)
{
  if (v.empty())
    return -1.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

using Clock = std::chrono::steady_clock;

// The options; 0 when they are good, else the exit status.
int parseOptions(int argc, char** argv, Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc)
      {
        std::fprintf(stderr, "latency_probe: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--rate")
      o.rate = std::atof(next());
    else if (a == "--seconds")
      o.seconds = std::atof(next());
    else if (a == "--warmup")
      o.warmup = std::atof(next());
    else if (a == "--width")
      o.width = std::atoi(next());
    else if (a == "--height")
      o.height = std::atoi(next());
    else if (a == "--queue-size")
      o.queue_size = std::atoi(next());
    else if (a == "--debug")
      o.debug = true;
    else if (a == "--json")
      o.json = next();
    else if (a == "--depth")
      o.depth = true;
    else
    {
      std::fprintf(stderr, "latency_probe: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (!(o.rate > 0) || o.width < 16 || o.height < 16)
  {
    std::fprintf(stderr, "latency_probe: bad --rate/--width/--height\n");
    return 2;
  }
  return 0;
}

// What the answer callback and the publishing loop share.
struct Timing
{
  std::mutex m;
  std::unordered_map<uint64_t, Clock::time_point> sent;  // stamp (ns) -> publish time
  std::vector<double> latency_ms;
  std::atomic<bool> timing{false};
  std::atomic<uint64_t> answered{0}, debug_images{0};
  // --depth: publish -> torso_3d (the same stamps, kept apart).
  std::unordered_map<uint64_t, Clock::time_point> sent_3d;
  std::vector<double> latency_3d_ms;

  void answer(const torso_tracker::TorsoStamped::ConstPtr& msg) { record(msg, sent, latency_ms, true); }
  void answer3d(const torso_tracker::TorsoStamped::ConstPtr& msg) { record(msg, sent_3d, latency_3d_ms, false); }

private:
  void record(const torso_tracker::TorsoStamped::ConstPtr& msg, std::unordered_map<uint64_t, Clock::time_point>& from,
              std::vector<double>& into, bool count)
  {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(m);
    auto it = from.find(msg->header.stamp.toNSec());
    if (it == from.end())
      return;
    if (timing)
    {
      into.push_back(std::chrono::duration<double, std::milli>(now - it->second).count());
      answered += count ? 1 : 0;
    }
    from.erase(it);
  }
};

struct Run
{
  uint64_t timed_published = 0;
  long rss_start = -1;
  Clock::time_point t_timed;
};

// Publishes the frames at the rate until the warm-up and the timed seconds are over.
Run publishFrames(const Options& o, const std::vector<cv::Mat>& frames, ros::Publisher& pub, ros::Publisher& info_pub,
                  Timing& t)
{
  Run run;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.rate));
  uint64_t published = 0;
  auto t_next = Clock::now();
  const auto t_begin = t_next;
  run.t_timed = t_begin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.warmup));
  const auto t_end = run.t_timed + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  uint64_t stamp_ns = 1000000000ull;
  while (ros::ok())
  {
    std::this_thread::sleep_until(t_next);
    const auto now = Clock::now();
    if (now >= t_end)
      break;
    if (!t.timing && now >= run.t_timed)
    {
      t.timing = true;
      run.rss_start = rssKb();
    }
    stamp_ns += static_cast<uint64_t>(1e9 / o.rate);  // increasing stamps: no tracker resets
    const sensor_msgs::ImagePtr img = frameMessage(frames, published, o.depth, stamp_ns);
    if (o.depth)
      info_pub.publish(cameraInfo(*img));  // first: the synchroniser has it when the torso arrives
    {
      std::lock_guard<std::mutex> lock(t.m);
      if (t.sent.size() > 100000)
        t.sent.clear();  // never answered (dropped by the queue): keep the bookkeeping bounded
      if (t.sent_3d.size() > 100000)
        t.sent_3d.clear();
      t.sent[stamp_ns] = Clock::now();
      if (o.depth)
        t.sent_3d[stamp_ns] = t.sent[stamp_ns];
    }
    pub.publish(img);
    ++published;
    if (t.timing)
      ++run.timed_published;
    t_next += period;
    if (t_next < Clock::now() - period * 4)
      t_next = Clock::now();  // the publisher itself fell behind: do not burst
  }
  return run;
}

void report(const Options& o, const Run& run, Timing& t)
{
  const double timed_s = std::chrono::duration<double>(Clock::now() - run.t_timed).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the last answers arrive
  t.timing = false;
  const long rss_end = rssKb();
  std::vector<double> lat, lat_3d;
  {
    std::lock_guard<std::mutex> lock(t.m);
    lat = t.latency_ms;
    lat_3d = t.latency_3d_ms;
  }
  const uint64_t timed_published = run.timed_published;
  const double sent_rate = static_cast<double>(timed_published) / timed_s;
  const double answered_rate = static_cast<double>(lat.size()) / timed_s;
  const double dropped = timed_published > 0 ? 1.0 - static_cast<double>(lat.size()) / timed_published : 0.0;
  const double max_ms = lat.empty() ? -1.0 : *std::max_element(lat.begin(), lat.end());
  std::printf("latency_probe: %dx%d, rate %.0f Hz (sent %.1f/s), %s, queue_size %d, %.1f s timed\n", o.width, o.height,
              o.rate, sent_rate, o.debug ? "debug_image subscribed" : "no debug_image subscriber", o.queue_size,
              timed_s);
  std::printf("  sent %lu, answered %zu (%.1f/s), dropped %.1f %%, debug images %lu\n",
              static_cast<unsigned long>(timed_published), lat.size(), answered_rate, 100.0 * dropped,
              static_cast<unsigned long>(t.debug_images.load()));
  std::printf("  latency ms: p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n", pct(lat, 0.5), pct(lat, 0.9), pct(lat, 0.99),
              max_ms);
  if (o.depth)
    std::printf("  depth pipeline (depth_silhouette -> torso_tracker; torso_3d after torso_position), answered 3-D "
                "%zu: torso_3d latency ms: p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n",
                lat_3d.size(), pct(lat_3d, 0.5), pct(lat_3d, 0.9), pct(lat_3d, 0.99),
                lat_3d.empty() ? -1.0 : *std::max_element(lat_3d.begin(), lat_3d.end()));
  std::printf("  RSS kB: start %ld end %ld\n", run.rss_start, rss_end);
  if (o.json.empty())
    return;
  std::ofstream j(o.json);
  j << "{\"width\": " << o.width << ", \"height\": " << o.height << ", \"rate\": " << o.rate
    << ", \"sent_rate\": " << sent_rate << ", \"debug\": " << (o.debug ? "true" : "false")
    << ", \"queue_size\": " << o.queue_size << ", \"seconds\": " << timed_s << ", \"sent\": " << timed_published
    << ", \"answered\": " << lat.size() << ", \"answered_rate\": " << answered_rate << ", \"dropped_fraction\": "
    << dropped << ", \"p50_ms\": " << pct(lat, 0.5) << ", \"p90_ms\": " << pct(lat, 0.9)
    << ", \"p99_ms\": " << pct(lat, 0.99) << ", \"max_ms\": " << max_ms << ", \"depth\": " << (o.depth ? "true" : "false")
    << ", \"answered_3d\": " << lat_3d.size() << ", \"p50_3d_ms\": " << pct(lat_3d, 0.5)
    << ", \"p99_3d_ms\": " << pct(lat_3d, 0.99) << ", \"rss_start_kb\": " << run.rss_start
    << ", \"rss_end_kb\": " << rss_end << "}\n";
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "latency_probe", ros::init_options::AnonymousName);
  Options o;
  if (const int bad = parseOptions(argc, argv, o))
    return bad;

  const std::string ns = "/latency_probe_" + std::to_string(getpid());
  const std::string tracker = ns + "/torso_tracker";
  ros::NodeHandle nh;
  nh.setParam(tracker + "/queue_size", o.queue_size);
  nh.setParam(tracker + "/lazy", false);

  if (o.depth)
  {
    nh.setParam(ns + "/depth_silhouette/lazy", false);
    o.warmup = std::max(o.warmup, (kEmptyRoomFrames + 30) / o.rate);  // the background learnt, a track found
  }
  nodelet::Loader loader;  // this process is the manager
  if (!loadNodelets(loader, o, ns))
  {
    std::fprintf(stderr, "latency_probe: cannot load the nodelets (devel/setup.bash sourced?)\n");
    return 1;
  }
  // Pre-built frames (allocation and drawing are not timed).
  const std::vector<cv::Mat> frames = makeFrames(o);

  Timing t;
  ros::Subscriber torso_sub = nh.subscribe<torso_tracker::TorsoStamped>(
      ns + "/torso", 1000, [&](const torso_tracker::TorsoStamped::ConstPtr& msg) { t.answer(msg); });
  ros::Subscriber torso_3d_sub;
  if (o.depth)
    torso_3d_sub = nh.subscribe<torso_tracker::TorsoStamped>(
        ns + "/torso_3d", 1000, [&](const torso_tracker::TorsoStamped::ConstPtr& msg) { t.answer3d(msg); });
  ros::Subscriber debug_sub;
  if (o.debug)
    debug_sub = nh.subscribe<sensor_msgs::Image>(ns + "/debug_image", 1,
                                                 [&](const sensor_msgs::Image::ConstPtr&) { ++t.debug_images; });
  ros::Publisher pub = nh.advertise<sensor_msgs::Image>(ns + "/image", 1);
  ros::Publisher info_pub = nh.advertise<sensor_msgs::CameraInfo>(ns + "/camera_info", 1);
  ros::AsyncSpinner spinner(1);
  spinner.start();

  // Wait for the connections (intra-process, but discovery goes through the master).
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while ((pub.getNumSubscribers() < (o.depth ? 2u : 1u) || torso_sub.getNumPublishers() == 0 ||
          (o.depth && (info_pub.getNumSubscribers() == 0 || torso_3d_sub.getNumPublishers() == 0)) ||
          (o.debug && debug_sub.getNumPublishers() == 0)) &&
         Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (pub.getNumSubscribers() == 0)
  {
    std::fprintf(stderr, "latency_probe: the nodelet did not subscribe\n");
    return 1;
  }

  const Run run = publishFrames(o, frames, pub, info_pub, t);
  report(o, run, t);
  spinner.stop();
  loader.clear();
  return 0;
}
