// The Foxglove WebSocket bridge node: see include/active_yoke/ros/bridge_nodelet.h and docs/console.md.
#include "active_yoke/ros/bridge_nodelet.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <random>
#include <sstream>
#include <thread>

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/package.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include "active_yoke/ControllerState.h"
#include "active_yoke/FeelState.h"
#include "active_yoke/CouplingState.h"
#include "active_yoke/CouplingTorque.h"
#include "active_yoke/MotorCommand.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/SafetyVerdict.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/util/realtime_priority.h"
#include "active_yoke/ros/param_helpers.h"
#include "active_yoke/ros/telemetry_publisher.h"

namespace active_yoke {

namespace {

class FunctionCallback : public ros::CallbackInterface {
 public:
  explicit FunctionCallback(std::function<void()> fn) : fn_(std::move(fn)) {}
  CallResult call() override {
    fn_();
    return Success;
  }

 private:
  std::function<void()> fn_;
};

constexpr long kDataPollNs = 5'000'000;  // the data thread takes what came every 5 ms (a wake-up per poll, not per message)
constexpr uint32_t kTopicQueue = 50;      // messages per topic between polls: 50 ms of a 1 kHz topic

void normalScheduling() {
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
}

// record.launch's topics: what a recorded session holds (scripts/session_report.py reads it).
std::vector<std::string> defaultRecordTopics(const std::vector<std::string>& yokes) {
  std::vector<std::string> topics;
  for (const std::string& y : yokes) {
    for (const char* t : {"hw/state", "hw/command", "controller/state", "coupling/torque", "safety/state",
                          "hw/configuration", "controller/configuration"}) {
      topics.push_back("/" + y + "/" + t);
    }
  }
  for (const char* t : {"/coupling/state", "/joint_states", "/tf", "/tf_static", "/diagnostics", "/rosout"}) {
    topics.push_back(t);
  }
  return topics;
}

std::string defaultRecordDirectory() {
  const char* ros_home = std::getenv("ROS_HOME");
  const char* home = std::getenv("HOME");
  const std::string base = ros_home && *ros_home ? ros_home : std::string(home && *home ? home : "/tmp") + "/.ros";
  return base + "/console_recordings";
}

std::string randomToken() {
  std::random_device rd;
  std::ostringstream s;
  for (int i = 0; i < 16; ++i) s << std::hex << std::setw(2) << std::setfill('0') << (rd() & 0xff);
  return s.str();
}

template <class S>
std::vector<uint8_t> serialize(const S& m) {
  std::vector<uint8_t> out(ros::serialization::serializationLength(m));
  ros::serialization::OStream s(out.data(), out.size());
  ros::serialization::serialize(s, m);
  return out;
}

bool sameValue(double a, double b) { return a == b || std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(a)); }

}  // namespace

BridgeNodelet::~BridgeNodelet() {
  if (server_) server_->stop();
  running_.store(false);
  if (data_thread_.joinable()) data_thread_.join();
  if (control_thread_.joinable()) control_thread_.join();
  for (auto& kv : topics_) kv.second.sub.shutdown();
  recording_timer_.stop();
  diagnostics_timer_.stop();
  if (recording_ && recording_->running()) recording_->stop();  // SIGINT: rosbag closes the bag
}

void BridgeNodelet::defer(std::function<void()> fn) {
  control_queue_.addCallback(boost::make_shared<FunctionCallback>(std::move(fn)));
}

void BridgeNodelet::onData(std::function<void()> fn) {
  data_queue_.addCallback(boost::make_shared<FunctionCallback>(std::move(fn)));
}

// A channel and its typed subscription: in the yokes' manager roscpp hands the message over by pointer (no
// serialization); the gate drops what no client takes before anything is serialized or posted.
template <class M>
void BridgeNodelet::addChannel(uint32_t id, const std::string& topic, std::vector<bridge::Channel>& channels) {
  channels.push_back(
      bridge::Channel{id, topic, "ros1", ros::message_traits::datatype<M>(), ros::message_traits::definition<M>()});
  Topic& t = topics_[id];
  t.name = topic;
  t.type = ros::message_traits::datatype<M>();
  bridge::SourceGate* gate = &t.gate;
  t.subscribe = [this, id, topic, gate] {
    bridge::WebSocketServer* server = server_.get();
    ros::SubscribeOptions ops;
    ops.initByFullCallbackType<const ros::MessageEvent<M const>&>(
        topic, kTopicQueue, [server, id, gate](const ros::MessageEvent<M const>& e) {
          const uint64_t t_ns = e.getReceiptTime().toNSec();
          if (!gate->accept(t_ns)) return;
          const M& m = *e.getConstMessage();
          auto bytes = std::make_shared<std::vector<uint8_t>>(ros::serialization::serializationLength(m));
          ros::serialization::OStream s(bytes->data(), static_cast<uint32_t>(bytes->size()));
          ros::serialization::serialize(s, m);
          server->publish(id, t_ns, std::move(bytes));
        });
    ops.callback_queue = &data_queue_;
    ops.transport_hints = ros::TransportHints().tcpNoDelay();  // as a plain node: over TCP
    return nh_.subscribe(ops);
  };
}

void BridgeNodelet::onInit() {
  // Every callback of this nodelet on its own queues (none on the manager's worker threads).
  nh_ = getNodeHandle();
  nh_.setCallbackQueue(&data_queue_);
  pnh_ = getPrivateNodeHandle();
  pnh_.setCallbackQueue(&data_queue_);
  ros::NodeHandle& pnh = pnh_;
  bridge::BridgeOptions options;
  bridge::WebSocketServerOptions wso;
  std::vector<std::string> yokes{"pilot", "copilot"};
  std::vector<std::string> targets;
  try {
    options.policy.bind_address = params::getString(pnh, "address", "127.0.0.1");
    wso.port = static_cast<uint16_t>(params::getInt(pnh, "port", 8765, 0, 65535, "TCP port; 0 = any free port"));
    options.policy.token = params::getString(pnh, "token", "");
    wso.static_root = params::getString(pnh, "web_root", ros::package::getPath("active_yoke") + "/web");
    options.default_max_rate_hz = params::getDouble(pnh, "default_rate_hz", 60.0, 0.1, 1000.0, "Hz");
    options.queue.max_frames =
        static_cast<std::size_t>(params::getInt(pnh, "queue_frames", 512, 1, 100000, "messages per client"));
    if (pnh.hasParam("yokes")) pnh.getParam("yokes", yokes);
    const int priority = params::getInt(pnh, "realtime_priority", 0, 0, 99,
                                        "the suite's SCHED_FIFO priority P in the yokes' manager; the data thread "
                                        "runs at P - 2, 0 = normal scheduling");
    data_priority_ = telemetryPriority(priority);
    bridge::SessionRecordingOptions rec;
    rec.directory = params::getString(pnh, "record_dir", defaultRecordDirectory());
    rec.topics = params::getStringList(pnh, "record_topics", defaultRecordTopics(yokes));
    std::string record_name = getName() + "_record";  // "/open/bridge" -> "open_bridge_record" (a node's own name)
    if (!record_name.empty() && record_name[0] == '/') record_name.erase(0, 1);
    std::replace(record_name.begin(), record_name.end(), '/', '_');
    rec.trailing_args = {"__name:=" + record_name};
    recording_ = std::make_unique<bridge::SessionRecording>(rec);
  } catch (const std::invalid_argument& e) {
    NODELET_FATAL("%s: %s", getName().c_str(), e.what());
    throw;
  } catch (const params::ParamError& e) {
    NODELET_FATAL("%s", e.what());
    throw;
  }
  if (options.policy.tokenRequired() && options.policy.token.empty()) {
    options.policy.token = randomToken();
    NODELET_WARN("%s: bound to %s (not loopback) without ~token: generated one; controls need ?token=%s",
                 getName().c_str(), options.policy.bind_address.c_str(), options.policy.token.c_str());
  }
  for (const std::string& y : yokes) {
    targets.push_back("/" + y + "/controller");
    options.policy.settable_parameters.push_back("/" + y + "/controller/*");
    options.policy.callable_services.push_back("/" + y + "/safety/reset");
    options.policy.callable_services.push_back("/" + y + "/hw/enable");
  }
  targets.push_back("/coupling");
  options.policy.settable_parameters.push_back("/coupling/*");
  const std::string record_service = pnh.resolveName("record");
  options.policy.callable_services.push_back(record_service);
  const std::string name = getName();
  options.name = "active_yoke " + name;
  options.log = [name](int level, const std::string& text) {
    if (level >= 2) ROS_ERROR("%s: %s", name.c_str(), text.c_str());
    else if (level == 1) ROS_WARN("%s: %s", name.c_str(), text.c_str());
    else ROS_INFO("%s: %s", name.c_str(), text.c_str());
  };

  try {
    server_.reset(new bridge::WebSocketServer(wso, options, this));
  } catch (const std::exception& e) {
    NODELET_FATAL("%s: %s", name.c_str(), e.what());
    throw;
  }

  // Channels: per yoke, then the pair's. Ids are stable for a given ~yokes.
  yokes_ = yokes;
  pnh.setParam("subscribed", false);
  uint32_t id = 1;
  std::vector<bridge::Channel> channels;
  for (const std::string& y : yokes) {
    const std::string ns = "/" + y + "/";
    addChannel<YokeState>(id++, ns + "hw/state", channels);
    addChannel<MotorCommand>(id++, ns + "hw/command", channels);
    addChannel<ControllerState>(id++, ns + "controller/state", channels);
    addChannel<SafetyState>(id++, ns + "safety/state", channels);
    addChannel<SafetyVerdict>(id++, ns + "safety/verdict", channels);
    addChannel<CouplingTorque>(id++, ns + "coupling/torque", channels);
    addChannel<std_msgs::String>(id++, ns + "hw/configuration", channels);
    addChannel<std_msgs::String>(id++, ns + "controller/configuration", channels);
  }
  addChannel<CouplingState>(id++, "/coupling/state", channels);
  addChannel<sensor_msgs::JointState>(id++, "/joint_states", channels);
  addChannel<diagnostic_msgs::DiagnosticArray>(id++, "/diagnostics", channels);
  addChannel<rosgraph_msgs::Log>(id++, "/rosout_agg", channels);
  // Added later, after the others so that their ids stay: the recording state, the force feel (issue 20).
  addChannel<std_msgs::String>(id++, pnh.resolveName("recording"), channels);
  for (const std::string& y : yokes) addChannel<FeelState>(id++, "/" + y + "/controller/feel_state", channels);
  std::vector<bridge::Service> services;
  uint32_t sid = 1;
  for (const std::string& y : yokes) {
    services.push_back({sid++, "/" + y + "/safety/reset", "std_srvs/Trigger",
                        ros::message_traits::definition<std_srvs::TriggerRequest>(),
                        ros::message_traits::definition<std_srvs::TriggerResponse>()});
    services.push_back({sid++, "/" + y + "/hw/enable", "std_srvs/SetBool",
                        ros::message_traits::definition<std_srvs::SetBoolRequest>(),
                        ros::message_traits::definition<std_srvs::SetBoolResponse>()});
  }
  services.push_back({sid++, record_service, "std_srvs/SetBool",
                      ros::message_traits::definition<std_srvs::SetBoolRequest>(),
                      ros::message_traits::definition<std_srvs::SetBoolResponse>()});
  server_->post([channels, services](bridge::Bridge& b) {
    for (const bridge::Channel& c : channels) b.addChannel(c);
    for (const bridge::Service& s : services) b.addService(s);
  });

  for (const std::string& t : targets) {
    Target& target = targets_[t];
    target.name = t;
    target.updates = nh_.subscribe<dynamic_reconfigure::Config>(
        t + "/parameter_updates", 1, [this, t](const dynamic_reconfigure::ConfigConstPtr& c) { onConfig(t, c); });
  }
  // /rosout itself, not /rosout_agg: no rosout node is needed (rostest), and only errors are kept.
  log_sub_ = nh_.subscribe("/rosout", 100, &BridgeNodelet::onLog, this);

  // The recording control: a ROS service of this node (rosservice call works too), which the bridge's clients call
  // through the allow-list like the suite's services; the state on a latched topic.
  recording_pub_ = pnh.advertise<std_msgs::String>("recording", 1, /*latch=*/true);
  publishRecording();
  record_srv_ = pnh.advertiseService("record", &BridgeNodelet::onRecord, this);
  recording_timer_ = nh_.createWallTimer(ros::WallDuration(0.2), [this](const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(recording_mutex_);
    if (!recording_->poll()) return;
    NODELET_INFO("%s: recording ended: %s", getName().c_str(), recording_->bag().c_str());
    publishRecording();
  });

  // The threads: started here, so from whichever thread loads the nodelet; each sets its own scheduling.
  running_.store(true);
  const std::string thread_prefix = name;
  data_thread_ = std::thread([this, thread_prefix] {
    nameThisThread("bridge_data");
    if (data_priority_ > 0) {
      const std::string refused = setRealtimePriority(data_priority_);
      if (!refused.empty()) {
        normalScheduling();
        NODELET_WARN("%s: data thread at normal priority: %s", thread_prefix.c_str(), refused.c_str());
      }
    } else {
      normalScheduling();
    }
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    while (running_.load(std::memory_order_relaxed) && ros::ok()) {
      data_queue_.callAvailable();
      next.tv_nsec += kDataPollNs;
      while (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
  });
  control_thread_ = std::thread([this] {
    nameThisThread("bridge_ctl");
    normalScheduling();
    while (running_.load(std::memory_order_relaxed) && ros::ok()) control_queue_.callAvailable(ros::WallDuration(0.1));
  });
  try {
    server_->start();
  } catch (const std::exception& e) {
    NODELET_FATAL("%s: %s", name.c_str(), e.what());
    throw;
  }
  pnh.setParam("bound_port", static_cast<int>(server_->port()));
  // The counters of core/bridge (what was refused, dropped, malformed) on /diagnostics, 1 Hz.
  updater_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh, name);
  updater_->setHardwareID("console bridge");
  updater_->add("bridge", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    const bridge::BridgeCounters c = server_->counters();
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, std::to_string(server_->clientCount()) + " clients");
    status.add("port", server_->port());
    status.add("clients now", server_->clientCount());
    status.add("connections", c.connections);
    status.add("control actions passed to the suite", c.control_actions);
    status.add("controls refused (policy, no token)", c.refused);
    status.add("malformed frames refused", c.malformed);
    status.add("oversized frames refused", c.oversized);
    status.add("message frames dropped (slow clients)", c.dropped);
    status.add("message frames queued", c.queued_data);
  });
  diagnostics_timer_ =
      nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_->force_update(); });
  const std::string host = options.policy.bind_address == "0.0.0.0" ? "<this machine>" : options.policy.bind_address;
  const std::string query = options.policy.tokenRequired() ? "?token=" + options.policy.token : "";
  NODELET_INFO("%s: console at http://%s:%u/%s  (Foxglove / Lichtblick: Foxglove WebSocket ws://%s:%u/%s)",
               name.c_str(), host.c_str(), server_->port(), query.c_str(), host.c_str(), server_->port(),
               query.c_str());
}

// ------------------------------------------------------------------------------------------------ topics

// Subscribing and unsubscribing on the data thread too: roscpp takes there the locks the publishers take.
void BridgeNodelet::onFirstSubscriber(uint32_t channel_id) {
  onData([this, channel_id] { subscribeTopic(channel_id); });
}

void BridgeNodelet::onLastUnsubscribed(uint32_t channel_id) {
  onData([this, channel_id] {
    auto it = topics_.find(channel_id);
    if (it == topics_.end()) return;
    it->second.sub.shutdown();
    it->second.sub = ros::Subscriber();
    publishSubscribed();
  });
}

void BridgeNodelet::onChannelPeriods(uint32_t channel_id, const std::vector<uint64_t>& periods_ns) {
  onData([this, channel_id, periods_ns] {
    auto it = topics_.find(channel_id);
    if (it != topics_.end()) it->second.gate.setPeriods(periods_ns);
  });
}

void BridgeNodelet::subscribeTopic(uint32_t channel_id) {
  auto it = topics_.find(channel_id);
  if (it == topics_.end() || it->second.sub) return;
  it->second.sub = it->second.subscribe();
  publishSubscribed();
}

void BridgeNodelet::publishSubscribed() {
  bool all = !yokes_.empty();
  for (const std::string& y : yokes_) {
    bool found = false;
    for (const auto& kv : topics_) found = found || (kv.second.name == "/" + y + "/hw/state" && kv.second.sub);
    all = all && found;
  }
  if (all == subscribed_) return;
  subscribed_ = all;
  pnh_.setParam("subscribed", all);
}

// ------------------------------------------------------------------------------------------------ parameters

void BridgeNodelet::onConfig(const std::string& target, const dynamic_reconfigure::ConfigConstPtr& config) {
  std::vector<bridge::Parameter> params;
  {
    std::lock_guard<std::mutex> lock(targets_mutex_);
    Target& t = targets_[target];
    t.config = *config;
    t.known = true;
    params = parametersOf(target, *config);
  }
  server_->post([params](bridge::Bridge& b) { b.updateParameters(params); });
}

std::vector<bridge::Parameter> BridgeNodelet::parametersOf(const std::string& target,
                                                           const dynamic_reconfigure::Config& c) const {
  std::vector<bridge::Parameter> out;
  for (const auto& p : c.doubles) out.push_back({target + "/" + p.name, p.value});
  for (const auto& p : c.ints) out.push_back({target + "/" + p.name, p.value});
  for (const auto& p : c.bools) out.push_back({target + "/" + p.name, static_cast<bool>(p.value)});
  for (const auto& p : c.strs) out.push_back({target + "/" + p.name, p.value});
  return out;
}

std::vector<bridge::Parameter> BridgeNodelet::currentParameters(const std::vector<std::string>& names) {
  std::lock_guard<std::mutex> lock(targets_mutex_);
  std::vector<bridge::Parameter> all;
  for (const auto& kv : targets_) {
    if (!kv.second.known) continue;
    for (bridge::Parameter& p : parametersOf(kv.first, kv.second.config)) all.push_back(std::move(p));
  }
  if (names.empty()) return all;
  std::vector<bridge::Parameter> out;
  for (const std::string& n : names) {
    for (const bridge::Parameter& p : all) {
      if (p.name == n) out.push_back(p);
    }
  }
  return out;
}

void BridgeNodelet::getParameters(bridge::ClientId client, const std::vector<std::string>& names,
                                  const std::string& request_id) {
  const std::vector<bridge::Parameter> params = currentParameters(names);
  server_->post([client, params, request_id](bridge::Bridge& b) { b.sendParameterValues(client, params, request_id); });
}

void BridgeNodelet::onLog(const rosgraph_msgs::LogConstPtr& log) {
  if (log->level < rosgraph_msgs::Log::ERROR) return;
  std::lock_guard<std::mutex> lock(log_mutex_);
  recent_errors_.emplace_back(ros::WallTime::now(), *log);
  while (recent_errors_.size() > 200) recent_errors_.pop_front();
}

// The reconfigured node's own error text ("<target>: ... refused ..."), waited for up to 2 s: it comes over
// /rosout, which may lag the service's answer.
std::string BridgeNodelet::refusalText(const std::string& target, const ros::WallTime& since) {
  const std::string prefix = target + ": ";
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(2.0);
  while (ros::ok() && ros::WallTime::now() < until) {
    {
      std::lock_guard<std::mutex> lock(log_mutex_);
      for (auto it = recent_errors_.rbegin(); it != recent_errors_.rend(); ++it) {
        if (it->first < since) break;
        if (it->second.msg.compare(0, prefix.size(), prefix) == 0 && it->second.msg.find("refused") != std::string::npos) {
          return it->second.msg.substr(prefix.size());
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return "";
}

void BridgeNodelet::setParameters(bridge::ClientId client, const std::string& origin,
                                  const std::vector<bridge::Parameter>& parameters, const std::string& request_id) {
  defer([this, client, origin, parameters, request_id] {
    // Group by target; each group is one set_parameters call with only its fields (what dynparam sends).
    std::map<std::string, std::vector<bridge::Parameter>> groups;
    std::vector<std::string> names, errors;
    for (const bridge::Parameter& p : parameters) {
      names.push_back(p.name);
      const std::size_t slash = p.name.rfind('/');
      const std::string target = slash == std::string::npos ? "" : p.name.substr(0, slash);
      bool known;
      {
        std::lock_guard<std::mutex> lock(targets_mutex_);
        known = targets_.count(target) && targets_[target].known;
      }
      if (!known) errors.push_back(p.name + ": no such reconfigurable node (or it has not published its values)");
      else groups[target].push_back(p);
    }
    for (auto& g : groups) {
      const std::string& target = g.first;
      dynamic_reconfigure::Config current;
      {
        std::lock_guard<std::mutex> lock(targets_mutex_);
        current = targets_[target].config;
      }
      dynamic_reconfigure::Reconfigure srv;
      std::vector<std::string> asked;
      for (const bridge::Parameter& p : g.second) {
        const std::string field = p.name.substr(target.size() + 1);
        bool found = false;
        for (const auto& d : current.doubles) {
          if (d.name != field) continue;
          found = true;
          if (!p.value.is_number()) {
            errors.push_back(p.name + " = " + p.value.dump() + " refused: must be a number");
          } else {
            dynamic_reconfigure::DoubleParameter dp;
            dp.name = field;
            dp.value = p.value.get<double>();
            srv.request.config.doubles.push_back(dp);
            asked.push_back(field);
          }
        }
        for (const auto& d : current.ints) {
          if (d.name != field) continue;
          found = true;
          if (!p.value.is_number_integer()) {
            errors.push_back(p.name + " = " + p.value.dump() + " refused: must be an integer");
          } else {
            dynamic_reconfigure::IntParameter ip;
            ip.name = field;
            ip.value = p.value.get<int>();
            srv.request.config.ints.push_back(ip);
            asked.push_back(field);
          }
        }
        for (const auto& d : current.bools) {
          if (d.name != field) continue;
          found = true;
          if (!p.value.is_boolean()) {
            errors.push_back(p.name + " = " + p.value.dump() + " refused: must be true or false");
          } else {
            dynamic_reconfigure::BoolParameter bp;
            bp.name = field;
            bp.value = p.value.get<bool>();
            srv.request.config.bools.push_back(bp);
            asked.push_back(field);
          }
        }
        if (!found) errors.push_back(p.name + ": no such parameter of " + target);
      }
      if (asked.empty()) continue;
      const ros::WallTime before = ros::WallTime::now();
      if (!ros::service::call(target + "/set_parameters", srv)) {
        errors.push_back(target + "/set_parameters could not be called (is " + target + " running?)");
        continue;
      }
      // A value the node answered differently is refused (the node keeps the old one, or clamps nothing: the
      // .cfg bounds are wider than the accepted ranges).
      std::vector<std::string> refused;
      for (const auto& d : srv.request.config.doubles) {
        for (const auto& r : srv.response.config.doubles) {
          if (r.name == d.name && !sameValue(r.value, d.value)) {
            std::ostringstream s;
            s << target << "/" << d.name << " = " << d.value << " refused, " << r.value << " stays";
            refused.push_back(s.str());
          }
        }
      }
      for (const auto& d : srv.request.config.ints) {
        for (const auto& r : srv.response.config.ints) {
          if (r.name == d.name && r.value != d.value) {
            refused.push_back(target + "/" + d.name + " = " + std::to_string(d.value) + " refused, " +
                              std::to_string(r.value) + " stays");
          }
        }
      }
      for (const auto& d : srv.request.config.bools) {
        for (const auto& r : srv.response.config.bools) {
          if (r.name == d.name && r.value != d.value) refused.push_back(target + "/" + d.name + " refused");
        }
      }
      {
        std::lock_guard<std::mutex> lock(targets_mutex_);
        targets_[target].config = srv.response.config;
      }
      if (refused.empty()) {
        NODELET_INFO("%s: %s: %s accepted", getName().c_str(), origin.c_str(), target.c_str());
        continue;
      }
      std::string text;
      for (const std::string& r : refused) text += (text.empty() ? "" : "; ") + r;
      const std::string why = refusalText(target, before);
      if (!why.empty()) text += ": " + why;
      NODELET_WARN("%s: %s: %s", getName().c_str(), origin.c_str(), text.c_str());
      errors.push_back(text);
    }
    const std::vector<bridge::Parameter> values = currentParameters(names);
    server_->post([client, values, request_id, errors](bridge::Bridge& b) {
      for (const std::string& e : errors) b.sendStatus(client, bridge::StatusLevel::Error, e);
      b.sendParameterValues(client, values, request_id);
    });
  });
}

// ------------------------------------------------------------------------------------------------ recording

void BridgeNodelet::publishRecording() {
  std_msgs::String m;
  m.data = recording_->running() ? recording_->bag() : "";
  recording_pub_.publish(m);
}

bool BridgeNodelet::onRecord(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(recording_mutex_);
  const std::string why = req.data ? recording_->start(static_cast<long long>(ros::WallTime::now().sec))
                                   : recording_->stop();
  res.success = why.empty();
  if (!res.success) res.message = why;
  else if (req.data) res.message = "recording to " + recording_->bag();
  else res.message = "stopping the recording of " + recording_->bag();
  if (res.success) {
    NODELET_INFO("%s: %s", getName().c_str(), res.message.c_str());
    publishRecording();
  } else {
    NODELET_WARN("%s: record(%s) refused: %s", getName().c_str(), req.data ? "true" : "false", why.c_str());
  }
  return true;
}

// ------------------------------------------------------------------------------------------------ services

void BridgeNodelet::callService(bridge::ClientId client, const std::string& origin, const bridge::Service& service,
                                uint32_t call_id, const std::string& /*encoding*/, const std::vector<uint8_t>& payload) {
  defer([this, client, origin, service, call_id, payload] { serviceCall(client, origin, service, call_id, payload); });
}

void BridgeNodelet::serviceCall(bridge::ClientId client, const std::string& origin, const bridge::Service& service,
                                uint32_t call_id, const std::vector<uint8_t>& payload) {
  std::string failure;
  std::vector<uint8_t> response;
  try {
    if (service.type == "std_srvs/Trigger") {
      std_srvs::Trigger srv;
      if (!ros::service::call(service.name, srv)) failure = service.name + " could not be called";
      else response = serialize(srv.response);
      if (failure.empty()) {
        NODELET_INFO("%s: %s: %s -> %s%s", getName().c_str(), origin.c_str(), service.name.c_str(),
                     srv.response.success ? "success" : "refused", srv.response.message.empty() ? "" :
                     (": " + srv.response.message).c_str());
      }
    } else if (service.type == "std_srvs/SetBool") {
      std_srvs::SetBool srv;
      std::vector<uint8_t> copy = payload;
      ros::serialization::IStream s(copy.data(), static_cast<uint32_t>(copy.size()));
      ros::serialization::deserialize(s, srv.request);
      if (!ros::service::call(service.name, srv)) failure = service.name + " could not be called";
      else response = serialize(srv.response);
      if (failure.empty()) {
        NODELET_INFO("%s: %s: %s(%s) -> %s%s", getName().c_str(), origin.c_str(), service.name.c_str(),
                     srv.request.data ? "true" : "false", srv.response.success ? "success" : "refused",
                     srv.response.message.empty() ? "" : (": " + srv.response.message).c_str());
      }
    } else {
      failure = "service type " + service.type + " not supported";
    }
  } catch (const ros::Exception& e) {
    failure = "request does not decode as " + service.type + ": " + e.what();
  }
  if (!failure.empty()) NODELET_WARN("%s: %s: %s", getName().c_str(), origin.c_str(), failure.c_str());
  const uint32_t service_id = service.id;
  server_->post([client, service_id, call_id, failure, response](bridge::Bridge& b) {
    if (failure.empty()) b.sendServiceResponse(client, service_id, call_id, "ros1", response);
    else b.sendServiceFailure(client, service_id, call_id, failure);
  });
}

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::BridgeNodelet, nodelet::Nodelet)
