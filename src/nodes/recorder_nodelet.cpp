// Real-time recorder nodelet: see include/active_yoke/ros/recorder_nodelet.h.
#include "active_yoke/ros/recorder_nodelet.h"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <filesystem>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <type_traits>

#include <pluginlib/class_list_macros.hpp>
#include <topic_tools/shape_shifter.h>

#include "active_yoke/ControllerState.h"
#include "active_yoke/CouplingState.h"
#include "active_yoke/CouplingTorque.h"
#include "active_yoke/MotorCommand.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/SafetyVerdict.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/ros/param_helpers.h"
#include "active_yoke/core/util/realtime_priority.h"
#include "active_yoke/ros/telemetry_publisher.h"

namespace active_yoke {

namespace {

using Subscribe = std::function<ros::Subscriber(ros::NodeHandle&, ros::SubscribeOptions&, RecorderNodelet*)>;

template <class M>
Subscribe typed() {
  return [](ros::NodeHandle& nh, ros::SubscribeOptions& ops, RecorderNodelet* self) {
    const std::string topic = ops.topic;
    ops.md5sum = ros::message_traits::md5sum<M>();
    ops.datatype = ros::message_traits::datatype<M>();
    ops.helper = boost::make_shared<ros::SubscriptionCallbackHelperT<const ros::MessageEvent<M const>&>>(
        [self, topic](const ros::MessageEvent<M const>& e) { self->write(topic, e); });
    return nh.subscribe(ops);
  };
}

// The suite's per-cycle topics by their last two names: subscribed typed, so that roscpp passes the published
// message itself (a ShapeShifter subscriber in the same process would make the 1 kHz publisher serialize).
const std::map<std::string, Subscribe>& typedTopics() {
  static const std::map<std::string, Subscribe> table{
      {"hw/state", typed<YokeState>()},           {"hw/command", typed<MotorCommand>()},
      {"controller/state", typed<ControllerState>()}, {"coupling/torque", typed<CouplingTorque>()},
      {"coupling/state", typed<CouplingState>()},  {"safety/state", typed<SafetyState>()},
      {"safety/verdict", typed<SafetyVerdict>()},
  };
  return table;
}

std::string lastTwoNames(const std::string& topic) {
  const std::size_t last = topic.rfind('/');
  if (last == std::string::npos || last == 0) return topic;
  const std::size_t before = topic.rfind('/', last - 1);
  return before == std::string::npos ? topic : topic.substr(before + 1);
}

}  // namespace

template <class M>
void RecorderNodelet::write(const std::string& topic, const ros::MessageEvent<M const>& e) {
  if (write_failed_.load(std::memory_order_relaxed)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // A bag cannot hold time zero (a latched message before the first /clock tick).
  const ros::Time t = std::max(e.getReceiptTime(), ros::TIME_MIN);
  // A failed write (disk full, the file removed) must not escape: out of the writer thread it would end the
  // shared manager, and the yokes' loops with it. Recording stops, loudly; the loops go on (issue 18, minor).
  try {
    if (std::is_same<M, topic_tools::ShapeShifter>::value) {
      bag_.write(topic, t, *e.getConstMessage(), e.getConnectionHeaderPtr());  // keeps callerid and latching
    } else {
      // rosbag looks a connection header up by comparing it whole (message definition included) for every
      // message: for the per-cycle topics that cost more than the rest of the write, so they go without one (the
      // bag's connection then carries type, md5sum and definition, not the publisher's callerid).
      bag_.write(topic, t, *e.getConstMessage());
    }
  } catch (const std::exception& ex) {
    std::snprintf(failure_.data(), failure_.size(), "%s", ex.what());
    write_failed_.store(true, std::memory_order_release);
    dropped_.fetch_add(1, std::memory_order_relaxed);
    NODELET_ERROR("%s: writing the bag failed (%s): recording stopped, the yokes run on", getName().c_str(), ex.what());
    return;
  }
  written_.fetch_add(1, std::memory_order_relaxed);
}

RecorderNodelet::~RecorderNodelet() {
  diagnostics_timer_.stop();
  running_.store(false);
  if (writer_.joinable()) writer_.join();
  for (auto& s : subs_) s.shutdown();
  subs_.clear();
  if (open_) {
    try {
      if (!write_failed_.load()) queue_.callAvailable();  // what came before the subscriptions closed
      bag_.close();
    } catch (const std::exception& e) {
      NODELET_ERROR("%s: closing the bag failed: %s", getName().c_str(), e.what());
    }
  }
}

void RecorderNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  std::vector<std::string> topics;
  std::string path;
  int queue_size = 2000;
  try {
    path = params::getString(pnh, "bag", "");
    if (path.empty()) throw params::ParamError(pnh.resolveName("bag") + ": required (the output bag file path)");
    topics = params::getStringList(pnh, "topics", {});
    if (topics.empty()) throw params::ParamError(pnh.resolveName("topics") + ": must name at least one topic");
    poll_period_ = params::getDouble(pnh, "poll_period", 0.02, 0.002, 1.0, "s");
    queue_size = params::getInt(pnh, "queue_size", 2000, 100, 100000, "messages");
    realtime_priority_ = params::getInt(pnh, "realtime_priority", 0, 0, 99, "SCHED_FIFO priority, 0 = normal");
    {
      std::error_code ec;  // a session directory that does not exist yet (identify.launch's OUTPUT/session.bag)
      const std::filesystem::path parent = std::filesystem::path(path).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    }
    bag_.open(path, rosbag::bagmode::Write);
    open_ = true;
    path_ = path;
  } catch (const std::exception& e) {
    params::reportFatal(getName(), e);
    throw;
  }
  pnh.setParam("recording", false);
  std::string list;
  for (const auto& name : topics) {
    ros::SubscribeOptions ops;
    ops.topic = nh.resolveName(name);
    ops.queue_size = static_cast<std::uint32_t>(queue_size);
    ops.callback_queue = &queue_;
    ops.transport_hints = ros::TransportHints().tcpNoDelay();  // for a publisher in another process
    const auto it = typedTopics().find(lastTwoNames(ops.topic));
    if (it != typedTopics().end()) {
      subs_.push_back(it->second(nh, ops, this));
    } else {
      const std::string topic = ops.topic;
      ops.md5sum = ros::message_traits::md5sum<topic_tools::ShapeShifter>();
      ops.datatype = ros::message_traits::datatype<topic_tools::ShapeShifter>();
      ops.helper = boost::make_shared<
          ros::SubscriptionCallbackHelperT<const ros::MessageEvent<topic_tools::ShapeShifter const>&>>(
          [this, topic](const ros::MessageEvent<topic_tools::ShapeShifter const>& e) { write(topic, e); });
      subs_.push_back(nh.subscribe(ops));
    }
    list += " " + ops.topic;
  }
  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID("bag " + path);
  updater_->add("recorder", this, &RecorderNodelet::diagnose);
  diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this, pnh](const ros::WallTimerEvent&) {
    updater_->force_update();
    if (write_failed_.load(std::memory_order_acquire) && !failure_reported_) {
      failure_reported_ = true;
      ros::NodeHandle(pnh).setParam("recording", false);
    }
  });
  running_.store(true);
  writer_ = std::thread([this] { run(); });
  pthread_setname_np(writer_.native_handle(), "recorder");
  pnh.setParam("recording", true);
  NODELET_INFO("%s: recording to %s (in-process, every %.0f ms):%s", getName().c_str(), path.c_str(),
               poll_period_ * 1e3, list.c_str());
}

void RecorderNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  if (write_failed_.load(std::memory_order_acquire)) {
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                   std::string("recording stopped: writing the bag failed: ") + failure_.data());
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "recording");
  }
  status.add("bag", path_);
  status.add("messages written", written_.load(std::memory_order_relaxed));
  status.add("messages not recorded (after a failed write)", dropped_.load(std::memory_order_relaxed));
}

void RecorderNodelet::run() {
  // Below the loops, like the telemetry threads: taking messages from the queue holds locks that the 1 kHz
  // publishers take too (roscpp's subscription and callback queues), which a thread preempted by the machine's
  // normal load would hold for milliseconds.
  const int priority = telemetryPriority(realtime_priority_);
  if (priority > 0) {
    const std::string refused = setRealtimePriority(priority);
    if (!refused.empty()) NODELET_WARN("%s: writer thread at normal priority: %s", getName().c_str(), refused.c_str());
  }
  const long period_ns = static_cast<long>(poll_period_ * 1e9);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  while (running_.load(std::memory_order_relaxed)) {
    queue_.callAvailable();
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
}

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::RecorderNodelet, nodelet::Nodelet)
