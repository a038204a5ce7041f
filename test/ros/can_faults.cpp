// Issue 10: faults injected by virtual_can_bench reach hw/state, /diagnostics and the monitor as on the bench.
#include "suite_fixture.h"

#include <diagnostic_msgs/DiagnosticArray.h>

#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/cob_id.h"
#include "can_spy.h"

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
  CanSpy hb_bus("unix:/tmp/active_yoke_rt_hbloss.can");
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
  // On the bus, from the drive's last heartbeat (0x701): the master's RPDO turns to zero torque and a disabling
  // controlword not before the 0.3 s heartbeat_timeout (three 100 ms periods), and the drive's TPDO reports it
  // disabled with zero torque soon after.
  const auto frames = hb_bus.snapshot();
  double t_last_hb = -1.0, t_master_off = -1.0, t_drive_off = -1.0;
  for (const auto& x : frames)
    if (can::frameId(x.f) == can::heartbeatCobId(1)) t_last_hb = x.t;
  ASSERT_GT(t_last_hb, 0.0) << "no heartbeat of the drive on the bus";
  for (const auto& x : frames) {
    if (x.t <= t_last_hb) continue;
    const std::uint32_t id = can::frameId(x.f);
    if (t_master_off < 0.0 && id == can::rpdoCobId(1, 1) && x.f.len >= 4) {
      const std::uint16_t cw = x.f.data[0] | (x.f.data[1] << 8);
      const std::int16_t target = static_cast<std::int16_t>(x.f.data[2] | (x.f.data[3] << 8));
      if ((cw & 0x000F) != 0x000F && target == 0) t_master_off = x.t;
    }
    if (t_drive_off < 0.0 && id == can::tpdoCobId(1, 1) && x.f.len == 8) {
      const std::uint16_t sw = x.f.data[0] | (x.f.data[1] << 8);
      const std::int16_t torque = static_cast<std::int16_t>(x.f.data[2] | (x.f.data[3] << 8));
      if (can::driveStateFromStatusword(sw) != can::DriveState::kOperationEnabled && torque == 0) t_drive_off = x.t;
    }
  }
  ASSERT_GT(t_master_off, 0.0) << "the master never commanded the drive off after its heartbeat stopped";
  ASSERT_GT(t_drive_off, 0.0) << "the drive never reported itself disabled with zero torque";
  std::printf("can_faults: after the drive's last heartbeat: master commands it off at %.3f s, drive off at %.3f s\n",
              t_master_off - t_last_hb, t_drive_off - t_last_hb);
  EXPECT_GE(t_master_off - t_last_hb, 0.3 - 0.002) << "off before the heartbeat timeout: not the heartbeat loss";
  EXPECT_LE(t_drive_off - t_last_hb, 0.3 + 0.1) << "three heartbeat periods, plus lockstep cycles on a loaded host";

  // Malformed frames: ignored and counted; the yoke runs on without a fault.
  for (const auto& [k, s] : byCycle(bad.snapshot()))
    ASSERT_EQ(s->fault_bits & (YokeState::FAULT_DRIVE | YokeState::FAULT_SENSOR), 0u) << k;
  EXPECT_GE(malformed_count, 300u) << "two malformed frames after each of 200 SYNCs";
}

ACTIVE_YOKE_ROSTEST_MAIN("can_faults_test")
