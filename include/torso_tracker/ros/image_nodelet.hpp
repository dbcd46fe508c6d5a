// The skeleton every image nodelet of the package shares: one image input (lazy, image_pipeline's connectCb
// pattern), ~queue_size / ~lazy, the parameter server read and a dynamic_reconfigure server whose accepted
// changes reach the image callback through a mailbox, the frame counters and the boundary catch. A nodelet
// derives from ImageNodelet<ItsConfig> and writes only what is its own: its outputs, its check of a config,
// how a config is applied, and what one image becomes.
//
// A new Config type needs the overloads readParamServer and acceptChanges (parameters.hpp), which the
// skeleton finds by argument-dependent lookup.
#pragma once

#include <torso_tracker/ros/exceptions.hpp>
#include <torso_tracker/ros/lazy_input.hpp>

#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <boost/thread/recursive_mutex.hpp>

#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace torso_tracker
{

/// What a nodelet's process() did with one image; the skeleton logs and counts from it.
struct ImageOutcome
{
  bool published = false;  ///< set right after the main output went out: a later failure is no drop
  std::string dropped;     ///< why the image was dropped (published stays false)
  bool time_reset = false; ///< the stamp went backwards and the nodelet's state was reset
};

template <class ConfigT>
class ImageNodelet : public nodelet::Nodelet
{
public:
  using Config = ConfigT;

  ~ImageNodelet() override
  {
    closeInput();  // a nodelet's destructor has done it with its outputs (shutdownImageNodelet); nothing then
    NODELET_INFO("%s: frames in %lu, out %lu, dropped %lu", name_.c_str(), static_cast<unsigned long>(frames_in_),
                 static_cast<unsigned long>(frames_out_), static_cast<unsigned long>(frames_dropped_));
  }

protected:
  /// `name` prefixes every log line; `reset_what` names what a backwards stamp resets ("tracker").
  ImageNodelet(std::string name, std::string reset_what)
      : name_(std::move(name)), reset_what_(std::move(reset_what))
  {
  }

  // ---- What a nodelet writes ------------------------------------------------------------------
  /// Reads the nodelet's own ~parameters and builds its processing state; runs before the reconfigure server.
  virtual void initProcessing(ros::NodeHandle& nh, ros::NodeHandle& pnh) = 0;
  /// Advertises the outputs with imageConnect() / rosConnect() as their connect callbacks; returns their topics.
  virtual std::vector<std::string> advertiseOutputs(ros::NodeHandle& nh, image_transport::ImageTransport& it) = 0;
  /// True while one of the outputs has a subscriber (the lazy input is open then).
  virtual bool outputsWanted() const = 0;
  /// A reconfigure request after acceptChanges: "" when the processing state would take it, else why not.
  virtual std::string validate(const Config& config) const = 0;
  /// Hands an accepted config to the processing state (in the image thread): "" or why it was not applied.
  virtual std::string apply(const Config& config) = 0;
  /// One image, in order, one at a time; may throw (the skeleton catches at the boundary).
  virtual void process(const sensor_msgs::ImageConstPtr& msg, ImageOutcome* outcome) = 0;

  /// Shuts the nodelet's own publishers down (from shutdownImageNodelet, in the nodelet's destructor).
  virtual void shutdownOutputs() = 0;
  /// A second input that opens and closes with the image input (the tracker's camera images, for the figures'
  /// colours); called with the connect mutex held after every change of the input. None by default.
  virtual void followInput(bool /*open*/, image_transport::ImageTransport& /*it*/) {}

  // ---- What the skeleton gives a nodelet -------------------------------------------------------
  /// The first thing of every nodelet's destructor. Members go in reverse order: the input, the publishers and the
  /// reconfigure server would go after the state their callbacks use (the nodelet's, destroyed before this base).
  /// Closes them first; each shutdown waits for its callback in progress and drops the queued ones (issue 19: a
  /// lock of a destroyed mutex at teardown).
  void shutdownImageNodelet()
  {
    closeInput();
    shutdownOutputs();
    reconfigure_server_.reset();
  }
  image_transport::SubscriberStatusCallback imageConnect()
  {
    return [this](const image_transport::SingleSubscriberPublisher&) { connectCb(); };
  }
  ros::SubscriberStatusCallback rosConnect()
  {
    return [this](const ros::SingleSubscriberPublisher&) { connectCb(); };
  }
  const std::string& inputTopic() const { return input_topic_; }
  const std::string& logName() const { return name_; }

private:
  using ReconfigureServer = dynamic_reconfigure::Server<Config>;

  void closeInput()
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    input_.close();
  }

  void onInit() override
  {
    try
    {
      ros::NodeHandle& nh = getNodeHandle();
      ros::NodeHandle& pnh = getPrivateNodeHandle();
      int queue_size = 1;
      pnh.param("queue_size", queue_size, 1);
      if (queue_size < 1)
      {
        NODELET_WARN("%s: ~queue_size %d < 1, using 1", name_.c_str(), queue_size);
        queue_size = 1;
      }
      bool lazy = true;
      pnh.param("lazy", lazy, true);
      initProcessing(nh, pnh);
      input_topic_ = nh.resolveName("image");
      startReconfigure(pnh);

      it_ = boost::make_shared<image_transport::ImageTransport>(nh);
      // connectCb() must not run between advertising and assigning the publishers.
      std::lock_guard<std::mutex> lock(connect_mutex_);
      input_.configure(it_, pnh, static_cast<uint32_t>(queue_size), lazy,
                       [this](const sensor_msgs::ImageConstPtr& msg) { imageCb(msg); });
      const std::vector<std::string> outputs = advertiseOutputs(nh, *it_);
      input_.update(false);  // opens the input now unless lazy
      followInput(input_.subscribed(), *it_);
      NODELET_INFO("%s: input %s, outputs %s, %s", name_.c_str(), input_topic_.c_str(), joinTopics(outputs).c_str(),
                   lazy ? "lazy (subscribes when an output has a subscriber)" : "always subscribed");
    }
    catch (const std::exception& e)
    {
      NODELET_ERROR("%s: initialisation failed: %s", name_.c_str(), e.what());
    }
  }

  void startReconfigure(ros::NodeHandle& pnh)
  {
    // A launch file's or rosparam's bad value is rejected alone (named in the log) and the parameter server
    // set to what runs; the server below then starts from these values.
    Config start = Config::__getDefault__();
    for (const std::string& error : readParamServer(pnh, &start))
      NODELET_ERROR("%s: %s", name_.c_str(), error.c_str());
    // Reads the initial values from the private namespace and calls configCb once (level ~0).
    reconfigure_server_ = std::make_unique<ReconfigureServer>(config_mutex_, pnh);
    reconfigure_server_->setCallback([this](Config& config, uint32_t level) { configCb(config, level); });
  }

  static std::string joinTopics(const std::vector<std::string>& topics)
  {
    std::string out;
    for (size_t i = 0; i < topics.size(); ++i)
      out += (i == 0 ? "" : i + 1 == topics.size() ? " and " : ", ") + topics[i];
    return out;
  }

  void connectCb()
  {
    try
    {
      std::lock_guard<std::mutex> lock(connect_mutex_);
      const std::string change = input_.update(outputsWanted());
      if (!change.empty())
        NODELET_DEBUG("%s: %s", name_.c_str(), change.c_str());
      followInput(input_.subscribed(), *it_);
    }
    catch (...)
    {
      NODELET_ERROR_THROTTLE(1.0, "%s: (un)subscribing %s failed: %s", name_.c_str(), input_topic_.c_str(),
                             describeCurrentException().c_str());
    }
  }

  // Called with config_mutex_ held by the server.
  void configCb(Config& config, uint32_t level)
  {
    try
    {
      // The server has clamped to the cfg ranges; not finite values and broken rules are set back here, and
      // the server then reports `config` as it is left: the state in effect.
      const Config current = config_generation_ > 0 ? config_ : Config::__getDefault__();
      for (const std::string& error : acceptChanges(current, &config))
        NODELET_ERROR("%s: %s", name_.c_str(), error.c_str());
      const std::string error = validate(config);
      if (!error.empty())
      {
        NODELET_ERROR("%s: rejected parameters (%s); keeping the previous ones", name_.c_str(), error.c_str());
        config = current;
        if (config_generation_ > 0)
          return;
      }
      config_ = config;
      ++config_generation_;
      NODELET_DEBUG("%s: parameters updated (level 0x%x)", name_.c_str(), level);
    }
    catch (...)
    {
      NODELET_ERROR("%s: reconfigure failed: %s", name_.c_str(), describeCurrentException().c_str());
    }
  }

  // The mailbox: the newest accepted config, applied once in the image thread.
  void applyPendingConfig()
  {
    Config config;
    uint64_t generation = 0;
    {
      boost::recursive_mutex::scoped_lock lock(config_mutex_);
      generation = config_generation_;
      if (generation == applied_generation_)
        return;
      config = config_;
    }
    const std::string error = apply(config);
    if (!error.empty())
      NODELET_ERROR_THROTTLE(1.0, "%s: parameters not applied: %s", name_.c_str(), error.c_str());
    applied_generation_ = generation;
  }

  void imageCb(const sensor_msgs::ImageConstPtr& msg)
  {
    ++frames_in_;
    ImageOutcome outcome;
    try
    {
      std::lock_guard<std::mutex> process_lock(process_mutex_);
      applyPendingConfig();
      process(msg, &outcome);
    }
    catch (...)  // cv_bridge, OpenCV, CGAL, std: none may reach the manager
    {
      outcome.dropped.clear();
      NODELET_ERROR_THROTTLE(1.0, "%s: image from %s: %s", name_.c_str(), input_topic_.c_str(),
                             describeCurrentException().c_str());
    }
    if (outcome.time_reset)
      NODELET_WARN("%s: time went backwards on %s (a looping bag?): %s reset", name_.c_str(), input_topic_.c_str(),
                   reset_what_.c_str());
    if (!outcome.dropped.empty())
      NODELET_ERROR_THROTTLE(1.0, "%s: dropped an image from %s: %s", name_.c_str(), input_topic_.c_str(),
                             outcome.dropped.c_str());
    if (!outcome.published)
    {
      ++frames_dropped_;
      return;
    }
    ++frames_out_;
    NODELET_DEBUG_THROTTLE(10.0, "%s: frames in %lu, out %lu, dropped %lu", name_.c_str(),
                           static_cast<unsigned long>(frames_in_), static_cast<unsigned long>(frames_out_),
                           static_cast<unsigned long>(frames_dropped_));
  }

  const std::string name_, reset_what_;
  boost::shared_ptr<image_transport::ImageTransport> it_;
  LazyImageInput input_;
  std::string input_topic_;

  std::mutex connect_mutex_;  // guards input_ and the publishers against connectCb during advertise()

  boost::recursive_mutex config_mutex_;  // shared with the reconfigure server
  std::unique_ptr<ReconfigureServer> reconfigure_server_;
  Config config_;                   // guarded by config_mutex_
  uint64_t config_generation_ = 0;  // guarded by config_mutex_; bumped on every accepted change

  std::mutex process_mutex_;  // only imageCb: a new subscription's callback must not overlap an old one's
  uint64_t applied_generation_ = 0;

  std::atomic<uint64_t> frames_in_{0}, frames_out_{0}, frames_dropped_{0};
};

}  // namespace torso_tracker
