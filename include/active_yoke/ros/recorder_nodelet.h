// The real-time recorder of the one-process layout (sim.launch shared_manager:=true, node /record): loaded into
// the manager that hosts both yokes and the coupling nodelet, it writes the same standard bag as `rosbag record`
// (every message with its connection header, receipt time) without a TCP link per topic.
//
// Why: over TCP every recorded message costs a write in the publisher (roscpp hands it to its poll thread, one
// wake-up per message) and a poll wake-up, a read and a queue hand-off in the recorder: with about ten 1 kHz
// topics that was 60-70 % of a core for `rosbag record` alone and a good part of each yoke's manager
// (docs/performance.md). In the same process roscpp hands the subscriber the published message itself (zero
// copy, no serialization on the loop thread) and pushes it onto this nodelet's own callback queue, which no
// thread waits on: the push wakes nobody. A thread of normal priority takes what came every ~poll_period and
// writes it, so the 1 kHz threads never wait for the disk.
//
// The suite's per-cycle topics are subscribed typed (by the topic's last two names, the table in the .cpp), the
// others (configuration, /tf, /diagnostics, /rosout) as topic_tools::ShapeShifter. A queue of ~queue_size
// messages per topic holds what comes between two polls; if the writer falls that far behind, the oldest are
// dropped by roscpp (the bag then has a gap: tests check it). Once every topic is subscribed it sets
// ~recording true, which the hardware (~wait_for_param) waits for before its sample 0.
//
// A failed write (disk full, a file-size limit, the file removed) stops the recording, never the manager: the
// writer catches it, the yokes' loops run on, and /diagnostics (task `recorder`) turns ERROR naming the bag and the
// error, with the messages written and dropped; ~recording goes false (issue 18, minor).
//
// Params: ~bag [path, required], ~topics [list, or one space-separated string], ~poll_period [s, 0.002-1,
// default 0.02], ~queue_size [messages per topic, 100-100000, default 2000], ~realtime_priority [the suite's P,
// 0-99, default 0: the writer thread runs at SCHED_FIFO P - 2 like the telemetry threads; 0 = normal].
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>

namespace active_yoke {

class RecorderNodelet : public nodelet::Nodelet {
 public:
  RecorderNodelet() = default;
  ~RecorderNodelet() override;

  // Appends a message to the bag (the writer thread only: subscriptions' callbacks run there).
  template <class M>
  void write(const std::string& topic, const ros::MessageEvent<M const>& e);

 private:
  void onInit() override;
  void run();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  rosbag::Bag bag_;
  bool open_ = false;
  double poll_period_ = 0.02;
  int realtime_priority_ = 0;
  ros::CallbackQueue queue_;  // served by the writer thread only
  std::vector<ros::Subscriber> subs_;
  std::atomic<bool> running_{false};
  std::thread writer_;
  std::atomic<std::uint64_t> written_{0};
  std::atomic<bool> write_failed_{false};   // a bag write threw (disk full): recording stopped
  std::atomic<std::uint64_t> dropped_{0};   // messages not recorded since
  std::array<char, 256> failure_{};         // why, written once by the writer thread before write_failed_
  std::string path_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;  // /diagnostics: recording, or why it stopped
  ros::WallTimer diagnostics_timer_;
  bool failure_reported_ = false;           // diagnostics timer only
};

}  // namespace active_yoke
