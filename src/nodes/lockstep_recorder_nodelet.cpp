// Lockstep recorder nodelet: see include/active_yoke/ros/lockstep_recorder_nodelet.h.
#include "active_yoke/ros/lockstep_recorder_nodelet.h"

#include <algorithm>
#include <filesystem>
#include <memory>

#include <pluginlib/class_list_macros.hpp>
#include <std_msgs/UInt64.h>

#include "active_yoke/MotorCommand.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/ros/param_helpers.h"

namespace active_yoke {

LockstepRecorderNodelet::~LockstepRecorderNodelet() {
  for (auto& s : subs_) s.shutdown();  // no callback may write once the bag is closing
  subs_.clear();
  if (open_) bag_.close();
}

void LockstepRecorderNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  std::vector<std::string> topics;
  std::string path;
  try {
    path = params::getString(pnh, "bag", "");
    if (path.empty()) throw params::ParamError(pnh.resolveName("bag") + ": required (the output bag file path)");
    const std::vector<std::string> yokes = params::getStringList(pnh, "yokes", {"pilot", "copilot"});
    topics = params::getStringList(pnh, "topics", {});
    if (yokes.empty()) throw params::ParamError(pnh.resolveName("yokes") + ": must not be empty");
    {
      std::error_code ec;  // a session directory that does not exist yet (identify.launch's OUTPUT/session.bag)
      const std::filesystem::path parent = std::filesystem::path(path).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    }
    bag_.open(path, rosbag::bagmode::Write);
    open_ = true;
    // The acknowledged topics are recorded whether listed or not.
    for (const auto& y : yokes) {
      const std::string ns = nh.resolveName(y);
      for (const char* leaf : {"/hw/state", "/hw/command"}) {
        const std::string t = ns + leaf;
        if (std::find(topics.begin(), topics.end(), t) == topics.end()) topics.push_back(t);
        acked_[t] = kNone;
      }
    }
  } catch (const std::exception& e) {
    params::reportFatal(getName(), e);
    throw;
  }
  ack_pub_ = pnh.advertise<std_msgs::UInt64>("ack", 16);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  std::string list;
  for (const auto& topic : topics) {
    const std::string t = nh.resolveName(topic);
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
    list += " " + t;
  }
  NODELET_INFO("lockstep_recorder: recording to %s:%s", path.c_str(), list.c_str());
}

void LockstepRecorderNodelet::onMessage(const std::string& topic,
                                        const ros::MessageEvent<topic_tools::ShapeShifter const>& e) {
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

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::LockstepRecorderNodelet, nodelet::Nodelet)
