// rostest flightgear_bridge: the bridge node against a fake FlightGear in this process that formats and parses
// with the shipped protocol files (core/flightgear's codec, which test_flightgear_protocol checks against
// FlightGear's own rules), sending at 8 Hz with +-40 ms of jitter. Each phase waits for an event; the negative
// ones ("nothing sent while the autopilot flies") start from a moment after which the bridge has provably seen the
// state (it published what it decoded from it), so that no timing margin is leaned on.
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "active_yoke/FeelAutopilot.h"
#include "active_yoke/FeelFlightState.h"
#include "active_yoke/FeelState.h"
#include "active_yoke/FeelTrim.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/flightgear/generic_codec.h"
#include "active_yoke/core/flightgear/udp_socket.h"

namespace fg = active_yoke::flightgear;

namespace {

constexpr double kPsf = 47.88025898;
constexpr double kTravel = 0.35;  // test/ros/flightgear_bridge.yaml axis.travel

struct FakeFlightGear {
  fg::GenericProtocol out, in, ap;
  fg::UdpSocket tx{"", 0, "127.0.0.1", 15701};
  fg::UdpSocket elevator_rx{"127.0.0.1", 15702};
  fg::UdpSocket ap_rx{"127.0.0.1", 15703};
  std::atomic<double> kt{100.0}, qbar{20.0}, elevator{0.0}, trim{0.0};
  std::atomic<bool> ap_pitch{false}, sending{true}, run{true};
  std::atomic<int> garbage{0};
  std::thread thread;

  explicit FakeFlightGear(const std::string& dir)
      : out(fg::loadGenericProtocol(dir + "/active_yoke-out.xml", fg::Direction::kOutput)),
        in(fg::loadGenericProtocol(dir + "/active_yoke-in.xml", fg::Direction::kInput)),
        ap(fg::loadGenericProtocol(dir + "/active_yoke-in-ap.xml", fg::Direction::kInput)) {
    thread = std::thread([this] { loop(); });
  }
  ~FakeFlightGear() {
    run = false;
    thread.join();
  }
  void loop() {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> jitter(-40, 40);
    while (run) {
      if (sending) {
        const double v[12] = {kt, qbar, 0.0, ap_pitch ? 1.0 : 0.0, 0.0, elevator, 0.0, trim, 0.0, 0.0, 3.0, 0.0};
        char buf[256];
        const int n = fg::writeDatagram(out, v, 12, buf, sizeof buf);
        if (n > 0) tx.send(buf, static_cast<std::size_t>(n));
      }
      if (garbage > 0) {
        const std::string bad = garbage % 2 ? "100.0,nan,0,0,0,0,0,0,0,0,0,0\n" : "nonsense";
        tx.send(bad.data(), bad.size());
        --garbage;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(125 + jitter(rng)));
    }
  }
  // What FlightGear would set from each datagram that arrived on a link since the last call.
  static std::vector<double> drain(fg::UdpSocket& s, const fg::GenericProtocol& p) {
    std::vector<double> got;
    char buf[256];
    int n;
    while ((n = s.receive(buf, sizeof buf)) > 0) {
      double v = 0.0;
      if (fg::readDatagram(p, buf, static_cast<std::size_t>(n), &v, 1).ok()) got.push_back(v);
    }
    return got;
  }
};

class BridgeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle nh;
    flight_sub_ = nh.subscribe<active_yoke::FeelFlightState>("/pilot/feel/flight_state", 50,
        [this](const active_yoke::FeelFlightState::ConstPtr& m) {
          std::lock_guard<std::mutex> l(m_);
          flight_ = *m;
          ++flight_count_;
          last_flight_wall_ = std::chrono::steady_clock::now();
        });
    ap_sub_ = nh.subscribe<active_yoke::FeelAutopilot>("/pilot/feel/autopilot", 50,
        [this](const active_yoke::FeelAutopilot::ConstPtr& m) { std::lock_guard<std::mutex> l(m_); ap_ = *m; });
    trim_sub_ = nh.subscribe<active_yoke::FeelTrim>("/pilot/feel/trim", 50,
        [this](const active_yoke::FeelTrim::ConstPtr& m) { std::lock_guard<std::mutex> l(m_); trim_ = *m; });
    diag_sub_ = nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 50,
        [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status) {
            if (s.name.find("flightgear link") == std::string::npos) continue;
            std::lock_guard<std::mutex> l(m_);
            diag_ = s;
          }
        });
    state_pub_ = nh.advertise<active_yoke::YokeState>("/pilot/hw/state", 10);
    feel_pub_ = nh.advertise<active_yoke::FeelState>("/pilot/controller/feel_state", 10, true);
    spinner_ = std::make_unique<ros::AsyncSpinner>(2);
    spinner_->start();
    publisher_ = std::thread([this] {
      ros::WallRate r(100.0);
      while (publishing_) {
        active_yoke::YokeState s;
        s.header.stamp = ros::Time::now();
        s.theta_y = theta_;
        state_pub_.publish(s);
        r.sleep();
      }
    });
    std::string dir;
    ros::NodeHandle("~").getParam("protocol_dir", dir);
    peer_ = std::make_unique<FakeFlightGear>(dir);
  }
  void TearDown() override {
    publishing_ = false;
    publisher_.join();
    peer_.reset();
    spinner_->stop();
  }
  bool waitFor(const std::function<bool()>& pred, double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return pred();
  }
  std::string diagValue(const std::string& key) {
    std::lock_guard<std::mutex> l(m_);
    for (const auto& kv : diag_.values) if (kv.key == key) return kv.value;
    return "";
  }

  std::mutex m_;
  active_yoke::FeelFlightState flight_;
  active_yoke::FeelAutopilot ap_;
  active_yoke::FeelTrim trim_;
  diagnostic_msgs::DiagnosticStatus diag_;
  int flight_count_ = 0;
  std::chrono::steady_clock::time_point last_flight_wall_;
  ros::Subscriber flight_sub_, ap_sub_, trim_sub_, diag_sub_;
  ros::Publisher state_pub_, feel_pub_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  std::atomic<double> theta_{0.0};
  std::atomic<bool> publishing_{true};
  std::thread publisher_;
  std::unique_ptr<FakeFlightGear> peer_;
};

TEST_F(BridgeTest, FlightGearAtItsRealCadence) {
  // 1. Flight state in: q of 20 psf (957.6 Pa) reaches the feel, filtered to within 0.5 %.
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(m_);
    return flight_count_ > 0 && std::fabs(flight_.dynamic_pressure - 20.0 * kPsf) < 0.005 * 20.0 * kPsf;
  }, 30.0)) << "q published: " << flight_.dynamic_pressure;
  EXPECT_NEAR(flight_.airspeed, 100.0 * 1852.0 / 3600.0, 0.01 * 51.4);

  // 2. The yoke out as the elevator: 0.07 rad of pull on 0.35 rad of travel = -0.2 (nose up).
  theta_ = 0.07;
  std::vector<double> sent;
  ASSERT_TRUE(waitFor([&] {
    for (double v : FakeFlightGear::drain(peer_->elevator_rx, peer_->in)) sent.push_back(v);
    return !sent.empty() && std::fabs(sent.back() + 0.2) < 2e-4;
  }, 20.0)) << "last elevator " << (sent.empty() ? 99.0 : sent.back());

  // 3. FlightGear's trim -0.1: the feel's neutral moves to 0.035 rad of pull, the elevator sent is less the trim.
  peer_->trim = -0.1;
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(m_); return std::fabs(trim_.target - 0.035) < 2e-4; }, 20.0))
      << trim_.target;
  EXPECT_TRUE(trim_.has_target);
  sent.clear();
  ASSERT_TRUE(waitFor([&] {
    for (double v : FakeFlightGear::drain(peer_->elevator_rx, peer_->in)) sent.push_back(v);
    return !sent.empty() && std::fabs(sent.back() + 0.1) < 2e-4;
  }, 20.0));

  // 4. The autopilot engages and asks -0.3: its target published (total -0.4 = 0.14 rad of pull), and from the
  //    moment the bridge said so, no elevator datagram (it would fight the autopilot).
  peer_->elevator = -0.3;
  peer_->ap_pitch = true;
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(m_); return bool(ap_.engaged); }, 20.0));
  FakeFlightGear::drain(peer_->elevator_rx, peer_->in);
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(m_); return std::fabs(ap_.position - 0.14) < 2e-4; }, 20.0))
      << ap_.position;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_TRUE(FakeFlightGear::drain(peer_->elevator_rx, peer_->in).empty());

  // 5. The pilot overrides (the feel says so): FlightGear's pitch lock is sent off, the pilot's elevator again.
  active_yoke::FeelState overridden;
  overridden.autopilot = "overridden";
  feel_pub_.publish(overridden);
  std::vector<double> lock;
  ASSERT_TRUE(waitFor([&] {
    for (double v : FakeFlightGear::drain(peer_->ap_rx, peer_->ap)) lock.push_back(v);
    return !lock.empty();
  }, 20.0));
  EXPECT_EQ(lock.front(), 0.0);
  ASSERT_TRUE(waitFor([&] { return !FakeFlightGear::drain(peer_->elevator_rx, peer_->in).empty(); }, 20.0));
  peer_->ap_pitch = false;  // FlightGear took it

  // 6. Malformed datagrams between the good ones: counted, ignored, the link stays live.
  peer_->garbage = 6;
  ASSERT_TRUE(waitFor([&] { const std::string v = diagValue("malformed (ignored)"); return !v.empty() && std::stoi(v) >= 6; },
                      30.0)) << diagValue("malformed (ignored)");
  EXPECT_NE(diagValue("last refusal").find("malformed"), std::string::npos);

  // 7. A 3.4 s gap, as FlightGear showed with rendering: after stale_time (1 s) nothing is published, the
  //    diagnostics say stale; FlightGear back, the inputs come back.
  peer_->sending = false;
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(m_);
    return std::chrono::steady_clock::now() - last_flight_wall_ > std::chrono::milliseconds(1500);
  }, 10.0));
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(m_); return diag_.message == "FlightGear link stale"; }, 10.0))
      << diag_.message;
  int before;
  {
    std::lock_guard<std::mutex> l(m_);
    before = flight_count_;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1900));  // the rest of the 3.4 s gap
  {
    std::lock_guard<std::mutex> l(m_);
    EXPECT_EQ(flight_count_, before);  // stale: nothing, so the feel's own staleness fades it
  }
  peer_->sending = true;
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(m_); return flight_count_ > before; }, 20.0));
  EXPECT_GE(std::stoi(diagValue("stale events")), 1);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "flightgear_bridge_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
