// Shared helpers of the rostest nodes: record every message of a topic, wait (wall-clock timeout) for a
// condition on the recorded data, look samples up by cycle. The suites run in lockstep, so the asserted
// quantities are cycles and sim time; wall time only bounds how long a test waits before it gives up.
#pragma once

#include <gtest/gtest.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpc.h>
#include <rosgraph_msgs/Clock.h>

#include <atomic>
#include <cmath>

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "active_yoke/CouplingTorque.h"
#include "active_yoke/MotorCommand.h"

namespace active_yoke {
namespace rostest {

// Generous for a loaded 2-core machine: lockstep may run far slower than real time there.
constexpr double kStartTimeout = 60.0;  // wall [s]: launch to the first message

template <class M>
class Recorder {
 public:
  using Ptr = typename M::ConstPtr;
  Recorder(ros::NodeHandle& nh, const std::string& topic, std::uint32_t queue = 100000) : topic_(topic) {
    sub_ = nh.subscribe<M>(topic, queue, [this](const Ptr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      msgs_.push_back(m);
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  std::vector<Ptr> snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return msgs_;
  }
  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return msgs_.size();
  }
  Ptr last() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return msgs_.empty() ? Ptr() : msgs_.back();
  }
  const std::string& topic() const { return topic_; }
  bool connected() const { return sub_.getNumPublishers() > 0; }

 private:
  std::string topic_;
  mutable std::mutex mutex_;
  std::vector<Ptr> msgs_;
  // Last, so it is destroyed first: the subscription's shutdown waits for a callback running on a spinner
  // thread, which must still find mutex_ and msgs_ alive (declared before them, a recorder destroyed while
  // messages arrive crashed the test node with SIGSEGV).
  ros::Subscriber sub_;
};

// Polls `done` every 5 ms (wall) until it holds or `timeout` wall seconds passed.
inline bool waitUntil(const std::function<bool()>& done, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.005).sleep();
  }
  return done();
}

// Waits until the recorder holds a message with cycle >= k (messages with a `cycle` field).
template <class M>
bool waitCycle(const Recorder<M>& r, std::uint64_t k, double timeout) {
  return waitUntil([&] {
    auto m = r.last();
    return m && m->cycle >= k;
  }, timeout);
}

// cycle -> message (the latest of duplicates, e.g. a re-sent t_0 state).
template <class Ptr>
std::map<std::uint64_t, Ptr> byCycle(const std::vector<Ptr>& v) {
  std::map<std::uint64_t, Ptr> m;
  for (const auto& p : v) m[p->cycle] = p;
  return m;
}

// Makes the test node one of the lockstep clock's "yokes" (list it in ~yokes as `rostest_gate`): it answers
// every /clock tick t_k with <ns>/hw/command cycle k once `ready()` holds (e.g. every recorder is connected),
// so the simulation cannot run ahead of the test's subscriptions and no sample is missed at start-up.
class LockstepGate {
 public:
  LockstepGate(ros::NodeHandle& nh, std::function<bool()> ready, const std::string& ns = "/rostest_gate",
               double period = 1e-3)
      : ready_(std::move(ready)), period_(period) {
    pub_ = nh.advertise<active_yoke::MotorCommand>(ns + "/hw/command", 16);
    coupling_pub_ = nh.advertise<active_yoke::CouplingTorque>(ns + "/coupling/torque", 16);  // ~gate_coupling
    sub_ = nh.subscribe<rosgraph_msgs::Clock>("/clock", 16, [this](const rosgraph_msgs::Clock::ConstPtr& c) {
      const long long k = std::llround(c->clock.toSec() / period_);
      if (k < 0 || (!open_ && !(open_ = ready_()))) return;
      active_yoke::MotorCommand m;
      m.cycle = static_cast<std::uint64_t>(k);
      active_yoke::CouplingTorque t;
      t.cycle = m.cycle;
      coupling_pub_.publish(t);
      pub_.publish(m);
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  bool open() const { return open_; }

 private:
  std::function<bool()> ready_;
  double period_;
  std::atomic<bool> open_{false};
  ros::Publisher pub_, coupling_pub_;
  ros::Subscriber sub_;
};

// Rough wall budget for `sim_seconds` of lockstep at a conservative 100 cycles per wall second.
inline double simBudget(double sim_seconds) { return 30.0 + sim_seconds * 10.0; }

// Kills a node's process: XML-RPC shutdown at the URI the master's lookupNode gives. `why` says what failed.
// Calls `method` of a node's XML-RPC API (ROS slave API) with the caller id and `extra` as parameters.
inline bool callNodeApi(const std::string& node, const std::string& method, const XmlRpc::XmlRpcValue* extra,
                        XmlRpc::XmlRpcValue& reply, std::string& why) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) {
    why = "lookupNode " + node + " failed";
    return false;
  }
  const std::string uri = payload;  // http://host:port/
  const auto host_begin = uri.find("://") + 3, colon = uri.rfind(':'), slash = uri.find('/', colon);
  XmlRpc::XmlRpcClient client(uri.substr(host_begin, colon - host_begin).c_str(),
                              std::stoi(uri.substr(colon + 1, slash - colon - 1)), "/");
  XmlRpc::XmlRpcValue params;
  params[0] = ros::this_node::getName();
  if (extra) params[1] = *extra;
  if (!client.execute(method.c_str(), params, reply)) {
    why = method + " call to " + uri + " failed";
    return false;
  }
  return true;
}

// Asks a node to shut down, as `rosnode kill` does.
inline bool killNode(const std::string& node, const std::string& reason, std::string& why) {
  XmlRpc::XmlRpcValue r(reason), reply;
  return callNodeApi(node, "shutdown", &r, reply, why);
}

// The process id of a node (slave API getPid), for signals (SIGSTOP: a hung or starved node).
inline int nodePid(const std::string& node, std::string& why) {
  XmlRpc::XmlRpcValue reply;
  if (!callNodeApi(node, "getPid", nullptr, reply, why)) return -1;
  if (reply.getType() != XmlRpc::XmlRpcValue::TypeArray || reply.size() < 3) {
    why = "getPid of " + node + ": unexpected reply";
    return -1;
  }
  return static_cast<int>(reply[2]);
}

}  // namespace rostest
}  // namespace active_yoke

// rostest gtest main: ros::init with the test node's name, callbacks on a background spinner.
#define ACTIVE_YOKE_ROSTEST_MAIN(node_name)                   \
  int main(int argc, char** argv) {                           \
    testing::InitGoogleTest(&argc, argv);                     \
    ros::init(argc, argv, node_name);                         \
    ros::NodeHandle nh;                                       \
    ros::AsyncSpinner spinner(2);                             \
    spinner.start();                                          \
    const int rc = RUN_ALL_TESTS();                           \
    spinner.stop();                                           \
    ros::shutdown();                                          \
    return rc;                                                \
  }
