// Issue 21: the bridge node on the lockstep two-yoke bench, seen by a Foxglove WebSocket client (websocketpp)
// on loopback, with every effect read back over ROS.
#include "suite_fixture.h"

#include <dynamic_reconfigure/Config.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include "../core/bridge_test_client.h"
#include "active_yoke/core/bridge/access_policy.h"
#include "active_yoke/ControllerState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;
using active_yoke::test::TestClient;
using nlohmann::json;

namespace {

int boundPort(const std::string& node) {
  int port = 0;
  waitUntil([&] { return ros::param::get(node + "/bound_port", port) && port > 0; }, kStartTimeout);
  return port;
}

std::string uri(int port, const std::string& query = "") {
  return "ws://127.0.0.1:" + std::to_string(port) + "/" + query;
}

// The channel of `topic` among the client's advertise messages (null when none).
json channelOf(TestClient& c, const std::string& topic) {
  json found;
  c.waitFor([&] {
    for (const json& t : c.texts_) {
      if (t["op"] != "advertise") continue;
      for (const json& ch : t["channels"]) {
        if (ch["topic"] == topic) found = ch;
      }
    }
    return !found.is_null();
  });
  return found;
}

template <class M>
M decode(const std::string& frame, std::size_t offset) {
  std::vector<uint8_t> bytes(frame.begin() + static_cast<long>(offset), frame.end());
  M m;
  ros::serialization::IStream s(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::deserialize(s, m);
  return m;
}

// Message data frames of one subscription id.
std::vector<std::string> framesOf(TestClient& c, uint32_t sub) {
  std::vector<std::string> out;
  for (const std::string& b : c.binaries_) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(b.data());
    if (b.size() >= 13 && p[0] == 1 && bridge::readU32(p + 1) == sub) out.push_back(b);
  }
  return out;
}

double configDouble(const dynamic_reconfigure::Config& c, const std::string& name) {
  for (const auto& d : c.doubles) {
    if (d.name == name) return d.value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::string serviceCall(uint32_t service, uint32_t call, const std::vector<uint8_t>& payload) {
  std::string f(1, '\x02');
  bridge::appendU32(f, service);
  bridge::appendU32(f, call);
  bridge::appendU32(f, 4);
  f += "ros1";
  f.append(payload.begin(), payload.end());
  return f;
}

uint32_t serviceId(TestClient& c, const std::string& name) {
  uint32_t id = 0;
  c.waitFor([&] {
    for (const json& t : c.texts_) {
      if (t["op"] != "advertiseServices") continue;
      for (const json& s : t["services"]) {
        if (s["name"] == name) id = s["id"];
      }
    }
    return id != 0;
  });
  return id;
}

// The service call response frame with this call id.
std::string responseOf(TestClient& c, uint32_t call) {
  std::string found;
  c.waitFor([&] {
    for (const std::string& b : c.binaries_) {
      const uint8_t* p = reinterpret_cast<const uint8_t*>(b.data());
      if (b.size() >= 13 && p[0] == 3 && bridge::readU32(p + 5) == call) found = b;
    }
    return !found.empty();
  }, 30.0);
  return found;
}

}  // namespace

TEST(Bridge, TheBenchThroughTheFoxgloveProtocol) {
  ros::NodeHandle nh;
  dynamic_reconfigure::Config pilot_config;
  std::mutex config_mutex;
  ros::Subscriber updates = nh.subscribe<dynamic_reconfigure::Config>(
      "/pilot/controller/parameter_updates", 10, [&](const dynamic_reconfigure::ConfigConstPtr& c) {
        std::lock_guard<std::mutex> l(config_mutex);
        pilot_config = *c;
      });
  Recorder<YokeState> pilot_state(nh, "/pilot/hw/state");
  const int port = boundPort("/bridge");
  ASSERT_GT(port, 0) << "the bridge did not start";
  TestClient c(uri(port));
  ASSERT_TRUE(c.waitOpen());

  // Channels carry the ros1 encoding and the message definition roscpp has for the type.
  const json pilot = channelOf(c, "/pilot/hw/state"), copilot = channelOf(c, "/copilot/hw/state"),
             ctl = channelOf(c, "/pilot/controller/state");
  ASSERT_FALSE(pilot.is_null());
  ASSERT_FALSE(copilot.is_null());
  EXPECT_EQ(pilot["encoding"], "ros1");
  EXPECT_EQ(pilot["schemaName"], "active_yoke/YokeState");
  EXPECT_EQ(pilot["schema"], ros::message_traits::definition<YokeState>());

  // Both yokes' hw/state at the full rate (asked), the pilot's controller state at the default 60 Hz.
  c.sendText(json{{"op", "subscribe"},
                  {"subscriptions",
                   {{{"id", 1}, {"channelId", pilot["id"]}, {"maxRateHz", 1000}},
                    {{"id", 2}, {"channelId", copilot["id"]}, {"maxRateHz", 1000}},
                    {{"id", 3}, {"channelId", ctl["id"]}}}}}
                 .dump());
  ASSERT_TRUE(c.waitFor([&] { return framesOf(c, 1).size() >= 200 && framesOf(c, 2).size() >= 200 &&
                                     framesOf(c, 3).size() >= 20; }, 120.0));
  std::vector<std::string> p, q, s;
  c.waitFor([&] {
    p = framesOf(c, 1);
    q = framesOf(c, 2);
    s = framesOf(c, 3);
    return true;
  });
  uint64_t last_cycle = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const YokeState m = decode<YokeState>(p[i], 13);
    if (i > 0) {
      EXPECT_GE(m.cycle, last_cycle);  // the lockstep start-up re-sends state 0
    }
    last_cycle = m.cycle;
    EXPECT_TRUE(std::isfinite(m.theta_y));
  }
  EXPECT_GT(decode<YokeState>(p.back(), 13).cycle, decode<YokeState>(p.front(), 13).cycle + 100);
  EXPECT_EQ(decode<YokeState>(p.back(), 13).drive_state, YokeState::DRIVE_ENABLED);  // (the first cycles may not be)
  EXPECT_GT(decode<YokeState>(q.back(), 13).cycle, 0u);
  // 60 Hz: one message per 1/60 s bucket of the stamps at most.
  for (std::size_t i = 1; i < s.size(); ++i) {
    const uint64_t a = bridge::readU64(reinterpret_cast<const uint8_t*>(s[i - 1].data()) + 5);
    const uint64_t b = bridge::readU64(reinterpret_cast<const uint8_t*>(s[i].data()) + 5);
    EXPECT_NE(a / 16666667ull, b / 16666667ull) << i;
  }

  // Ja 0.5: the controller's Ja, read over ROS (its parameter_updates, then controller/state in force).
  std::size_t n0 = c.textCount();
  c.sendText(R"({"op": "setParameters", "parameters": [{"name": "/pilot/controller/Ja", "value": 0.5}], "id": "s1"})");
  json values = c.waitOp("parameterValues", n0);
  ASSERT_FALSE(values.is_null());
  EXPECT_EQ(values["id"], "s1");
  ASSERT_TRUE(waitUntil([&] {
    std::lock_guard<std::mutex> l(config_mutex);
    return configDouble(pilot_config, "Ja") == 0.5;
  }, 30.0));
  Recorder<ControllerState> ctl_ros(nh, "/pilot/controller/state");
  ASSERT_TRUE(waitUntil([&] {
    auto last = ctl_ros.last();
    return last && std::fabs(last->Ja - 0.5) < 1e-3;
  }, 60.0)) << "Ja in force did not reach 0.5";

  // An unsafe Ja (below the yoke's own inertia): refused with the controller's own text, 0.5 stays.
  n0 = c.textCount();
  c.sendText(R"({"op": "setParameters", "parameters": [{"name": "/pilot/controller/Ja", "value": 0.01}], "id": "s2"})");
  values = c.waitOp("parameterValues", n0);
  ASSERT_FALSE(values.is_null());
  const json refusal = c.waitOp("status", n0);
  ASSERT_FALSE(refusal.is_null());
  EXPECT_EQ(refusal["level"], 2);
  const std::string text = refusal["message"];
  EXPECT_NE(text.find("/pilot/controller/Ja = 0.01 refused, 0.5 stays"), std::string::npos) << text;
  EXPECT_NE(text.find("old values kept"), std::string::npos) << text;  // the controller's ROS_ERROR
  for (const json& v : values["parameters"]) {
    if (v["name"] == "/pilot/controller/Ja") {
      EXPECT_EQ(v["value"], 0.5);
    }
  }
  {
    std::lock_guard<std::mutex> l(config_mutex);
    EXPECT_EQ(configDouble(pilot_config, "Ja"), 0.5);
  }

  // hw/enable false then true through the protocol: the drive state over ROS follows.
  const uint32_t enable = serviceId(c, "/pilot/hw/enable"), reset = serviceId(c, "/pilot/safety/reset");
  ASSERT_NE(enable, 0u);
  c.sendBinary(serviceCall(enable, 11, {0}));
  std::string r = responseOf(c, 11);
  ASSERT_FALSE(r.empty());
  EXPECT_TRUE(decode<std_srvs::SetBoolResponse>(r, 17).success);
  EXPECT_TRUE(waitUntil([&] { auto s = pilot_state.last(); return s && s->drive_state == YokeState::DRIVE_DISABLED; },
                        30.0));
  c.sendBinary(serviceCall(enable, 12, {1}));
  r = responseOf(c, 12);
  ASSERT_FALSE(r.empty());
  EXPECT_TRUE(decode<std_srvs::SetBoolResponse>(r, 17).success);
  EXPECT_TRUE(waitUntil([&] { auto s = pilot_state.last(); return s && s->drive_state == YokeState::DRIVE_ENABLED; },
                        30.0));
  c.sendBinary(serviceCall(reset, 13, {}));
  r = responseOf(c, 13);
  ASSERT_FALSE(r.empty());
  const std_srvs::TriggerResponse tr = decode<std_srvs::TriggerResponse>(r, 17);
  std_srvs::Trigger direct;
  ASSERT_TRUE(ros::service::call("/pilot/safety/reset", direct));
  EXPECT_EQ(tr.success, direct.response.success);  // the same answer as a ROS call gets

  // No client can publish a motor command: refused, and the bridge never publishes hw/command.
  n0 = c.textCount();
  c.sendText(R"({"op": "advertise", "channels": [{"id": 5, "topic": "/pilot/hw/command", "encoding": "ros1",
      "schemaName": "active_yoke/MotorCommand"}]})");
  const json no = c.waitOp("status", n0);
  EXPECT_NE(no["message"].get<std::string>().find("never"), std::string::npos) << no.dump();
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  ASSERT_TRUE(ros::master::execute("getSystemState", args, result, payload, true));
  int checked = 0;
  for (int i = 0; i < payload[0].size(); ++i) {
    const std::string topic = payload[0][i][0];
    if (!bridge::isForbiddenPublication(topic, "")) continue;
    ++checked;
    for (int j = 0; j < payload[0][i][1].size(); ++j) {
      const std::string publisher = payload[0][i][1][j];
      EXPECT_TRUE(publisher != "/bridge" && publisher != "/open/bridge") << publisher << " publishes " << topic;
    }
  }
  EXPECT_GE(checked, 6);  // both yokes' hw/command, safety/verdict, coupling/torque (and /clock)
}

TEST(Bridge, BoundToANonLocalAddressControlsNeedTheToken) {
  ros::NodeHandle nh;
  const int port = boundPort("/open/bridge");
  ASSERT_GT(port, 0);
  dynamic_reconfigure::Config cfg;
  std::mutex m;
  ros::Subscriber updates = nh.subscribe<dynamic_reconfigure::Config>(
      "/pilot/controller/parameter_updates", 10, [&](const dynamic_reconfigure::ConfigConstPtr& c) {
        std::lock_guard<std::mutex> l(m);
        cfg = *c;
      });
  ASSERT_TRUE(waitUntil([&] { std::lock_guard<std::mutex> l(m); return !cfg.doubles.empty(); }, 30.0));
  const double ka0 = [&] { std::lock_guard<std::mutex> l(m); return configDouble(cfg, "Ka"); }();
  const double ka1 = ka0 + 0.25;
  const std::string set = json{{"op", "setParameters"},
                               {"parameters", {{{"name", "/pilot/controller/Ka"}, {"value", ka1}}}}}
                              .dump();
  {
    TestClient anon(uri(port));
    ASSERT_TRUE(anon.waitOpen());
    EXPECT_EQ(anon.waitOp("serverInfo")["metadata"]["control"], "false");
    const std::size_t n0 = anon.textCount();
    anon.sendText(set);
    json status;
    anon.waitFor([&] {
      for (std::size_t i = n0; i < anon.texts_.size(); ++i) {
        if (anon.texts_[i]["op"] == "status" && anon.texts_[i]["message"].get<std::string>().find("refused") != std::string::npos) {
          status = anon.texts_[i];
        }
      }
      return !status.is_null();
    });
    EXPECT_NE(status["message"].get<std::string>().find("read-only"), std::string::npos) << status.dump();
  }
  ros::WallDuration(1.0).sleep();
  {
    std::lock_guard<std::mutex> l(m);
    EXPECT_EQ(configDouble(cfg, "Ka"), ka0);  // unchanged
  }
  TestClient owner(uri(port, "?token=t21-secret"));
  ASSERT_TRUE(owner.waitOpen());
  owner.sendText(set);
  EXPECT_TRUE(waitUntil([&] { std::lock_guard<std::mutex> l(m); return configDouble(cfg, "Ka") == ka1; }, 30.0));
}

ACTIVE_YOKE_ROSTEST_MAIN("bridge_test")
