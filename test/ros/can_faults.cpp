// Issue 10: faults injected by virtual_can_bench reach hw/state, /diagnostics and the monitor as on the bench.
#include "suite_fixture.h"

#include <diagnostic_msgs/DiagnosticArray.h>

#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {

// hw/state with the wall time it arrived.
struct Stamped {
  YokeState::ConstPtr s;
  double wall;
};
class WallRecorder {
 public:
  WallRecorder(ros::NodeHandle& nh, const std::string& topic) {
    sub_ = nh.subscribe<YokeState>(topic, 100000, [this](const YokeState::ConstPtr& m) {
      std::lock_guard<std::mutex> l(m_);
      v_.push_back({m, ros::WallTime::now().toSec()});
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  std::vector<Stamped> snapshot() const {
    std::lock_guard<std::mutex> l(m_);
    return v_;
  }
  bool connected() const { return sub_.getNumPublishers() > 0; }

 private:
  mutable std::mutex m_;
  std::vector<Stamped> v_;
  ros::Subscriber sub_;
};

std::string diagnosticValue(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values)
    if (kv.key == key) return kv.value;
  return "";
}

}  // namespace

TEST(CanFaults, EmcyHeartbeatLossAndMalformedFrames) {
  ros::NodeHandle nh;
  Recorder<YokeState> emcy(nh, "/emcy/hw/state");
  Recorder<SafetyState> emcy_safety(nh, "/emcy/safety/state");
  WallRecorder hb(nh, "/hbloss/hw/state");
  Recorder<YokeState> bad(nh, "/malformed/hw/state");
  Recorder<diagnostic_msgs::DiagnosticArray> diag(nh, "/diagnostics");
  LockstepGate gate(nh, [&] { return emcy.connected() && hb.connected() && bad.connected() && emcy_safety.connected(); });
  const std::uint64_t k_end = 3000;
  ASSERT_TRUE(waitCycle(emcy, k_end, simBudget(3.0)));
  ASSERT_TRUE(waitCycle(bad, k_end, 60.0));
  ASSERT_TRUE(waitUntil([&] { auto v = hb.snapshot(); return !v.empty() && v.back().s->cycle >= k_end; }, 60.0));
  ros::WallDuration(1.5).sleep();  // two diagnostics periods

  // EMCY: FAULT_DRIVE and DRIVE_FAULT after t = 1.5 s, never before; a monitor trip; the decoded error.
  const auto e = byCycle(emcy.snapshot());
  std::uint64_t k_fault = 0;
  for (const auto& [k, s] : e) {
    if (k < 1500) {
      ASSERT_EQ(s->fault_bits & YokeState::FAULT_DRIVE, 0u) << k;
    }
    if (!k_fault && (s->fault_bits & YokeState::FAULT_DRIVE)) k_fault = k;
  }
  ASSERT_GT(k_fault, 0u) << "no FAULT_DRIVE";
  EXPECT_LE(k_fault, 1505u);
  EXPECT_EQ(e.at(k_fault + 2)->drive_state, YokeState::DRIVE_FAULT);
  EXPECT_EQ(e.at(k_fault + 5)->torque_applied, 0.0);
  bool tripped = false;
  for (const auto& s : emcy_safety.snapshot()) tripped |= s->tripped;
  EXPECT_TRUE(tripped) << "the monitor did not trip on the drive fault";
  bool decoded = false;
  std::uint64_t malformed_count = 0;
  for (const auto& a : diag.snapshot())
    for (const auto& st : a->status) {
      if (st.name.find("emcy") != std::string::npos && st.name.find("can") != std::string::npos &&
          diagnosticValue(st, "last fault").find("0x2310 (continuous over-current)") != std::string::npos)
        decoded = true;
      if (st.name.find("malformed") != std::string::npos && st.name.find("can") != std::string::npos) {
        const std::string v = diagnosticValue(st, "malformed / unknown frames ignored");
        if (!v.empty()) malformed_count = std::max<std::uint64_t>(malformed_count, std::stoull(v));
      }
    }
  EXPECT_TRUE(decoded) << "no /diagnostics status of the emcy yoke with the decoded EMCY";

  // Heartbeat loss: zero torque and the drive disabled within three heartbeat periods (0.3 s) of the stop.
  const auto h = hb.snapshot();
  double wall_stop = -1.0, wall_fault = -1.0;
  for (const auto& x : h) {
    if (wall_stop < 0.0 && x.s->cycle >= 1500) wall_stop = x.wall;
    if (wall_fault < 0.0 && (x.s->fault_bits & YokeState::FAULT_DRIVE)) wall_fault = x.wall;
  }
  ASSERT_GT(wall_fault, 0.0) << "heartbeat loss not detected";
  std::printf("can_faults: heartbeat loss detected %.3f s (wall) after the stop\n", wall_fault - wall_stop);
  EXPECT_LE(wall_fault - wall_stop, 0.3 + 0.1) << "three 100 ms periods after the last heartbeat";
  const YokeState::ConstPtr last = h.back().s;
  EXPECT_NE(last->drive_state, YokeState::DRIVE_ENABLED);
  EXPECT_EQ(last->torque_applied, 0.0);

  // Malformed frames: ignored and counted; the yoke runs on without a fault.
  for (const auto& [k, s] : byCycle(bad.snapshot()))
    ASSERT_EQ(s->fault_bits & (YokeState::FAULT_DRIVE | YokeState::FAULT_SENSOR), 0u) << k;
  EXPECT_GE(malformed_count, 300u) << "two malformed frames after each of 200 SYNCs";
}

ACTIVE_YOKE_ROSTEST_MAIN("can_faults_test")
