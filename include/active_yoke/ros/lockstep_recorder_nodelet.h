// The bag recorder of the lockstep simulation (node /record when sim.launch runs lockstep:=true record:=true).
//
// Why not `rosbag record`: it subscribes with a queue of 100 messages per topic and nothing slows the lockstep
// simulation down for it, so on a loaded machine, where the simulation outruns it, it drops runs of cycles.
// This nodelet writes the same standard bag (rosbag_storage, every message with its connection header, receipt
// time on the suite's clock) but takes part in the lockstep: it subscribes with unbounded queues and publishes
// on ~ack (std_msgs/UInt64) the last cycle up to which it holds every yoke's hw/state and hw/command.
// lockstep_clock (~recorder_ack) does not run more than ~recorder_window cycles ahead of that, and every
// per-cycle publisher queues 1000 messages (topic_queues.h), so nothing is dropped on either side.
// In real time, record.launch keeps `rosbag record`: there the loop must never wait for a recorder.
// All callbacks run on the nodelet's single-threaded queue, so bag writes are serialized without a lock.
//
// Params: ~bag [path, required], ~topics [list of topic names, or one space-separated string], ~yokes [list of
// namespaces whose hw/state and hw/command are acknowledged, default [pilot, copilot]].
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>

namespace active_yoke {

class LockstepRecorderNodelet : public nodelet::Nodelet {
 public:
  LockstepRecorderNodelet() = default;
  ~LockstepRecorderNodelet() override;

 private:
  static constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();

  void onInit() override;
  void onMessage(const std::string& topic, const ros::MessageEvent<topic_tools::ShapeShifter const>& event);

  rosbag::Bag bag_;
  bool open_ = false;
  std::map<std::string, std::uint64_t> acked_;  // acknowledged topic -> highest cycle written
  std::uint64_t published_ack_ = kNone;
  ros::Publisher ack_pub_;
  std::vector<ros::Subscriber> subs_;
};

}  // namespace active_yoke
