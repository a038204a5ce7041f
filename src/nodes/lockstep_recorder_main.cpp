// The bag recorder of the lockstep simulation (node /record when sim.launch runs lockstep:=true record:=true).
//
// Why not `rosbag record`: it subscribes with a queue of 100 messages per topic and nothing slows the lockstep
// simulation down for it, so on a loaded machine, where the simulation outruns it, it dropped runs of 10 to
// 400 cycles. This node writes the same standard bag (rosbag_storage, every message with its connection
// header, receipt time on the suite's clock) but takes part in the lockstep: it subscribes with unbounded
// queues and publishes on ~ack (std_msgs/UInt64) the last cycle up to which it holds every yoke's hw/state and
// hw/command. lockstep_clock (~recorder_ack) does not run more than ~recorder_window cycles ahead of that, and
// every per-cycle publisher queues 1000 messages (topic_queues.h), so nothing is dropped on either side.
// In real time, record.launch keeps `rosbag record`: there the loop must never wait for a recorder.
//
// Params: ~bag [path, required], ~topics [list of topic names, or one space-separated string], ~yokes [list of
// namespaces whose hw/state and hw/command are acknowledged, default [pilot, copilot]].
#include <algorithm>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <std_msgs/UInt64.h>
#include <topic_tools/shape_shifter.h>

#include "active_yoke/MotorCommand.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/ros/param_helpers.h"

namespace active_yoke {
namespace {

std::vector<std::string> stringList(ros::NodeHandle& pnh, const std::string& name, std::vector<std::string> fallback) {
  std::vector<std::string> list;
  if (pnh.getParam(name, list)) return list;
  std::string text;
  if (pnh.getParam(name, text)) {
    std::istringstream words(text);
    for (std::string w; words >> w;) list.push_back(w);
    return list;
  }
  if (pnh.hasParam(name)) throw params::ParamError(pnh.resolveName(name) + ": must be a list of strings");
  return fallback;
}

class LockstepRecorder {
 public:
  explicit LockstepRecorder(ros::NodeHandle& pnh) {
    ros::NodeHandle nh;
    const std::string path = params::getString(pnh, "bag", "");
    if (path.empty()) throw params::ParamError(pnh.resolveName("bag") + ": required (the output bag file path)");
    const std::vector<std::string> yokes = stringList(pnh, "yokes", {"pilot", "copilot"});
    std::vector<std::string> topics = stringList(pnh, "topics", {});
    if (yokes.empty()) throw params::ParamError(pnh.resolveName("yokes") + ": must not be empty");
    bag_.open(path, rosbag::bagmode::Write);

    // The acknowledged topics are recorded whether listed or not.
    for (const auto& y : yokes) {
      const std::string ns = ros::names::resolve(y);
      for (const char* leaf : {"/hw/state", "/hw/command"}) {
        const std::string t = ns + leaf;
        if (std::find(topics.begin(), topics.end(), t) == topics.end()) topics.push_back(t);
        acked_[t] = kNone;
      }
    }
    ack_pub_ = pnh.advertise<std_msgs::UInt64>("ack", 16);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    for (const auto& topic : topics) {
      const std::string t = ros::names::resolve(topic);
      ros::SubscribeOptions ops;
      ops.topic = t;
      ops.queue_size = 0;  // unbounded: the lockstep window bounds what can pile up
      ops.md5sum = ros::message_traits::md5sum<topic_tools::ShapeShifter>();
      ops.datatype = ros::message_traits::datatype<topic_tools::ShapeShifter>();
      ops.transport_hints = hints;
      ops.helper = boost::make_shared<
          ros::SubscriptionCallbackHelperT<const ros::MessageEvent<topic_tools::ShapeShifter const>&>>(
          [this, t](const ros::MessageEvent<topic_tools::ShapeShifter const>& e) { onMessage(t, e); });
      subs_.push_back(nh.subscribe(ops));
    }
    std::string list;
    for (const auto& t : topics) list += " " + ros::names::resolve(t);
    ROS_INFO("lockstep_recorder: recording to %s:%s", path.c_str(), list.c_str());
  }

  ~LockstepRecorder() {
    subs_.clear();  // no callback may write once the bag is closing
    bag_.close();
  }

 private:
  static constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();

  void onMessage(const std::string& topic, const ros::MessageEvent<topic_tools::ShapeShifter const>& e) {
    const auto& msg = e.getConstMessage();
    // Before the first /clock tick (latched topics, /rosout) the time is zero, which a bag cannot hold.
    const ros::Time t = std::max(ros::Time::now(), ros::TIME_MIN);
    bag_.write(topic, t, *msg, e.getConnectionHeaderPtr());
    auto it = acked_.find(topic);
    if (it == acked_.end()) return;
    // The cycle is a uint64 right after the header in both YokeState and MotorCommand; read it typed.
    std::uint64_t cycle = kNone;
    if (msg->getDataType() == ros::message_traits::datatype<YokeState>()) {
      cycle = msg->instantiate<YokeState>()->cycle;
    } else if (msg->getDataType() == ros::message_traits::datatype<MotorCommand>()) {
      cycle = msg->instantiate<MotorCommand>()->cycle;
    }
    if (cycle == kNone) return;
    it->second = (it->second == kNone) ? cycle : std::max(it->second, cycle);
    std::uint64_t low = kNone;
    for (const auto& kv : acked_) {
      if (kv.second == kNone) return;  // a topic has not delivered its first message yet
      low = std::min(low, kv.second);
    }
    if (published_ack_ != kNone && low <= published_ack_) return;
    published_ack_ = low;
    std_msgs::UInt64 ack;
    ack.data = low;
    ack_pub_.publish(ack);
  }

  rosbag::Bag bag_;
  std::map<std::string, std::uint64_t> acked_;  // acknowledged topic -> highest cycle written
  std::uint64_t published_ack_ = kNone;
  ros::Publisher ack_pub_;
  std::vector<ros::Subscriber> subs_;
};

}  // namespace
}  // namespace active_yoke

int main(int argc, char** argv) {
  ros::init(argc, argv, "lockstep_recorder");
  ros::NodeHandle pnh("~");
  try {
    active_yoke::LockstepRecorder recorder(pnh);
    ros::spin();  // one thread: bag writes are serialized without a lock
  } catch (const std::exception& e) {
    active_yoke::params::reportFatal(ros::this_node::getName(), e);
    ros::shutdown();
    return 1;
  }
  return 0;
}
