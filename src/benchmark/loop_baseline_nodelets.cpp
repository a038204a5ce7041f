// The naive baseline of scripts/loop_benchmark (issue 11): what a plain roscpp 1 kHz exchange costs on this
// machine, against which the suite's loop figures are read as ratios. `BaselinePing` publishes a stamped header
// (std_msgs/Header, seq = cycle) on `ping` every millisecond on absolute deadlines; `BaselineEcho` answers each
// with a new header on `pong`, as any node would (make_shared per message, tcpNoDelay, queue 1, default
// scheduling). The ping side times each answer (publication of ping k -> arrival of pong k) in a LatencyHistogram
// and writes the same JSON keys as the hardware node's ~latency_report at shutdown (~report).
#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include <boost/make_shared.hpp>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Header.h>

#include "active_yoke/core/hardware/latency_histogram.h"
#include "active_yoke/core/util/monotonic_time.h"

namespace active_yoke {

class BaselineEcho : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    pub_ = nh.advertise<std_msgs::Header>("pong", 1);
    sub_ = nh.subscribe<std_msgs::Header>("ping", 1, [this](const std_msgs::Header::ConstPtr& m) {
      auto r = boost::make_shared<std_msgs::Header>(*m);
      pub_.publish(r);
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

class BaselinePing : public nodelet::Nodelet {
 public:
  ~BaselinePing() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    if (!report_.empty()) writeReport();
  }

 private:
  static constexpr std::size_t kRing = 1024;
  static constexpr std::int64_t kPeriodNs = 1000000;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    getPrivateNodeHandle().param<std::string>("report", report_, "");
    pub_ = nh.advertise<std_msgs::Header>("ping", 1);
    sub_ = nh.subscribe<std_msgs::Header>("pong", 1, [this](const std_msgs::Header::ConstPtr& m) {
      const std::uint64_t k = m->seq, newest = sent_cycle_.load(std::memory_order_acquire);
      if (k > newest || newest - k >= kRing - 1) return;
      const std::int64_t ns = monotonicNs() - sent_ns_[k % kRing].load(std::memory_order_relaxed);
      latency_.record(ns);
      if (ns > kPeriodNs) late_.fetch_add(1, std::memory_order_relaxed);
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    thread_ = std::thread([this] { run(); });
  }

  void run() {
    // Wait for the echo to be connected both ways before counting.
    while (running_ && ros::ok() && (pub_.getNumSubscribers() == 0 || sub_.getNumPublishers() == 0))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    std::uint64_t k = 0;
    while (running_ && ros::ok()) {
      addNanoseconds(next, kPeriodNs);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
      }
      auto m = boost::make_shared<std_msgs::Header>();
      m->seq = static_cast<std::uint32_t>(++k);
      m->stamp = ros::Time::now();
      sent_ns_[k % kRing].store(monotonicNs(), std::memory_order_relaxed);
      sent_cycle_.store(k, std::memory_order_release);
      pub_.publish(m);
      sent_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  void writeReport() const {
    std::FILE* f = std::fopen(report_.c_str(), "w");
    if (!f) {
      ROS_ERROR("cannot write ~report %s: %s", report_.c_str(), std::strerror(errno));
      return;
    }
    const double n = static_cast<double>(std::max<std::uint64_t>(1, sent_.load()));
    // A ping never answered is a miss too (queue 1 drops under load).
    const std::uint64_t lost = sent_.load() > latency_.count() ? sent_.load() - latency_.count() : 0;
    std::fprintf(f,
                 "{\"cycles\": %llu, \"commands_timed\": %llu, \"p50_us\": %.1f, \"p90_us\": %.1f, \"p99_us\": %.1f, "
                 "\"p999_us\": %.1f, \"max_us\": %.1f, \"misses_per_1e5\": %.2f, \"lost_per_1e5\": %.2f}\n",
                 static_cast<unsigned long long>(sent_.load()), static_cast<unsigned long long>(latency_.count()),
                 latency_.percentileUs(0.5), latency_.percentileUs(0.9), latency_.percentileUs(0.99),
                 latency_.percentileUs(0.999), latency_.maxUs(),
                 1e5 * static_cast<double>(late_.load() + lost) / n, 1e5 * static_cast<double>(lost) / n);
    std::fclose(f);
  }

  std::string report_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  std::thread thread_;
  std::atomic<bool> running_{true};
  std::array<std::atomic<std::int64_t>, kRing> sent_ns_{};
  std::atomic<std::uint64_t> sent_cycle_{0}, sent_{0}, late_{0};
  LatencyHistogram latency_;
};

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::BaselinePing, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(active_yoke::BaselineEcho, nodelet::Nodelet)
