// The master heartbeat thread's own bus connection failing (issue 18, minors: "the heartbeat thread at the loop's
// priority and loud when its bus fails"; docs/can.md "What each fault does", row "the heartbeat thread's bus fails").
//
// CanDriveBackend's heartbeat thread opens its own connection to the bus. If that connection closes (the hub drops
// it, a socket error) or refuses its heartbeats, the drive's consumer of the master heartbeat (0x1016) will stop
// the drive some 300 ms later; the backend must not wait for that: from the next cycle it reports FAULT_DRIVE with
// the cause's text and takes the torque off itself, over the loop's own connection.
//
// The bus is a hub with the virtual drive and module on it; the backend reaches it through a relay in this test
// (a unix SEQPACKET server that forwards each connection to the hub), so the test can close or refuse exactly the
// heartbeat thread's connection (the backend opens the loop's connection first, then starts the thread). The
// torque is measured at the drive (VirtualCanDrive's torque in effect), never from the backend. Rows of the fault
// campaign (layout "core") go to $AY_FAULT_CAMPAIGN_DIR when it is set (test/ros/campaign_row.h).
#include <gtest/gtest.h>

#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../../ros/campaign_row.h"
#include "active_yoke/core/can/can_hub.h"
#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/virtual_drive.h"
#include "active_yoke/core/can/virtual_sensor_module.h"
#include "active_yoke/core/can_hardware/can_drive_backend.h"
#include "active_yoke/core/config/bench_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/safety/command_guard.h"  // fault:: bits

namespace active_yoke {
namespace {

using namespace can;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;
constexpr int kTorquePm = 31;  // 1 N.m at the yoke = round(1000 / 32) per mille at the drive

int connectUnix(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
  if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    if (fd >= 0) ::close(fd);
    return -1;
  }
  return fd;
}

// A unix SEQPACKET server at `path` that forwards each client connection to the hub at `hub_path` and back. The
// n-th connection (0-based, accept order) can be closed (the client reads end of file) or made to refuse the
// client's frames (shutdown(SHUT_RD) on the relay's end: the client's send fails with EPIPE, as a refusing bus).
class Relay {
 public:
  Relay(const std::string& path, const std::string& hub_path) : path_(path), hub_path_(hub_path) {
    ::unlink(path_.c_str());
    listen_fd_ = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path_.c_str());
    if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::listen(listen_fd_, 16) != 0)
      throw std::runtime_error("relay: cannot listen at " + path_ + ": " + std::strerror(errno));
    thread_ = std::thread([this] { run(); });
  }
  ~Relay() {
    stop_ = true;
    thread_.join();
    for (Pair& p : pairs_) {
      if (p.client >= 0) ::close(p.client);
      if (p.hub >= 0) ::close(p.hub);
    }
    ::close(listen_fd_);
    ::unlink(path_.c_str());
  }
  std::string iface() const { return "unix:" + path_; }
  std::size_t connections() {
    std::lock_guard<std::mutex> l(m_);
    return pairs_.size();
  }
  void close(std::size_t n) {
    std::lock_guard<std::mutex> l(m_);
    Pair& p = pairs_.at(n);
    ::close(p.client);
    ::close(p.hub);
    p.client = p.hub = -1;
  }
  void refuse(std::size_t n) {
    std::lock_guard<std::mutex> l(m_);
    Pair& p = pairs_.at(n);
    ::shutdown(p.client, SHUT_RD);
    p.refused = true;
  }

 private:
  struct Pair {
    int client = -1, hub = -1;
    bool refused = false;
  };
  void run() {
    std::vector<pollfd> fds;
    std::vector<std::pair<std::size_t, bool>> who;  // pair index, true: the client side
    while (!stop_) {
      {
        std::lock_guard<std::mutex> l(m_);
        fds.assign(1, pollfd{listen_fd_, POLLIN, 0});
        who.assign(1, {0, false});
        for (std::size_t i = 0; i < pairs_.size(); ++i) {
          if (pairs_[i].client < 0) continue;
          if (!pairs_[i].refused) {
            fds.push_back(pollfd{pairs_[i].client, POLLIN, 0});
            who.push_back({i, true});
          }
          fds.push_back(pollfd{pairs_[i].hub, POLLIN, 0});
          who.push_back({i, false});
        }
      }
      if (::poll(fds.data(), fds.size(), 2) <= 0) continue;
      std::lock_guard<std::mutex> l(m_);
      if (fds[0].revents & POLLIN) {
        const int c = ::accept(listen_fd_, nullptr, nullptr);
        if (c >= 0) {
          Pair p;
          p.client = c;
          p.hub = connectUnix(hub_path_);
          pairs_.push_back(p);
        }
      }
      for (std::size_t k = 1; k < fds.size(); ++k) {
        if (fds[k].revents == 0) continue;
        Pair& p = pairs_[who[k].first];
        if (p.client < 0) continue;  // closed by the test meanwhile
        const int from = who[k].second ? p.client : p.hub;
        const int to = who[k].second ? p.hub : p.client;
        char buf[64];
        for (;;) {
          const ssize_t n = ::recv(from, buf, sizeof buf, MSG_DONTWAIT);
          if (n <= 0) break;
          ::send(to, buf, static_cast<std::size_t>(n), MSG_DONTWAIT | MSG_NOSIGNAL);
        }
      }
    }
  }
  std::string path_, hub_path_;
  int listen_fd_ = -1;
  std::mutex m_;
  std::vector<Pair> pairs_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// A hub with the virtual drive and sensor module in their own thread; what is in effect at the drive is watched.
class Bench {
 public:
  Bench()
      : hub_path_("/tmp/active_yoke_camp_rt_hb_" + std::to_string(::getpid()) + "_" + std::to_string(n_) + ".hub"),
        relay_path_("/tmp/active_yoke_camp_rt_hb_" + std::to_string(::getpid()) + "_" + std::to_string(n_++) + ".relay") {
    hub_ = std::make_unique<CanHub>(hub_path_, 4096);
    hub_thread_ = std::thread([this] { hub_->run(); });
    dev_thread_ = std::thread([this] { run(); });
    while (!powered_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    relay_ = std::make_unique<Relay>(relay_path_, hub_path_);
  }
  ~Bench() {
    relay_.reset();
    stop_ = true;
    dev_thread_.join();
    hub_->stop();
    hub_thread_.join();
  }
  Relay& relay() { return *relay_; }
  std::string iface() const { return relay_->iface(); }

  std::atomic<int> applied{0};              // the drive's torque in effect [per mille]
  std::atomic<int> state{-1};
  std::atomic<double> zero_at{0.0};         // when the drive's torque last went from nonzero to 0 [s]
  std::atomic<std::uint64_t> syncs{0};      // SYNCs the drive received
  std::atomic<std::uint64_t> zero_sync{0};  // the SYNC count when the torque last went to 0
  std::atomic<double> last_master_hb{0.0};  // the master's last heartbeat at the drive [s]
  std::atomic<std::uint64_t> master_losses{0};

 private:
  void run() {
    CanTransport port = CanTransport::open("unix:" + hub_path_);
    VirtualDriveConfig dc;
    dc.rated_torque_mnm = 320;
    dc.rated_current_ma = 3000;
    VirtualCanDrive drive(dc);
    for (std::uint16_t idx : {0x1400, 0x1800, 0x1801}) drive.od().addInteger(idx, 2, 1, OdAccess::kReadWrite, 0xFF);
    VirtualSensorConfig sc;
    sc.node_id = 17;
    VirtualSensorModule sensor(sc);
    drive.powerOn(now(), port);
    sensor.powerOn(now(), port);
    powered_ = true;
    drive.setFeedback(0, 0, 0);
    sensor.setInputs(80, 1600);  // 0.1 N.m, 0.1 rad
    CanFrame f;
    while (!stop_) {
      port.waitReadable(1);
      while (port.receive(f) == ReceiveResult::kFrame) {
        const double t = now();
        if (frameId(f) == heartbeatCobId(0x7F)) last_master_hb = t;
        drive.onFrame(f, t, port);
        sensor.onFrame(f, t, port);
        if (frameId(f) == kSyncCobId) ++syncs;
        watch(drive);
      }
      drive.poll(now(), port);
      sensor.poll(now(), port);
      watch(drive);
      master_losses = drive.masterHeartbeatLosses();
    }
  }
  void watch(const VirtualCanDrive& drive) {
    if (applied.load() != 0 && drive.appliedTorque() == 0) {
      zero_at = now();
      zero_sync = syncs.load();
    }
    applied = drive.appliedTorque();
    state = static_cast<int>(drive.state());
  }
  static inline int n_ = 0;
  std::string hub_path_, relay_path_;
  std::unique_ptr<CanHub> hub_;
  std::unique_ptr<Relay> relay_;
  std::thread hub_thread_, dev_thread_;
  std::atomic<bool> stop_{false}, powered_{false};
};

CanDriveBackendConfig configFor(const std::string& iface) {
  const BenchConfig bench = loadBenchConfig(kRoot + "/config/bench.yaml");
  const YokeConfig yc = loadYokeConfig(kRoot + "/config/yoke.yaml");
  CanDriveBackendConfig c;
  c.bus = bench.yoke("pilot", "bench.yaml");
  c.bus.can_interface = iface;
  c.bus.boot_timeout = 3.0;
  c.startup_writes = benchDriveStartupWrites(bench, c.bus, yc);
  c.gear_ratio = yc.plant.gear_ratio;
  c.receive_timeout = 0.2;     // wide receive window: load cannot make a TPDO late
  c.loop_stall_timeout = 0.0;  // the loop watchdog and the drive's RPDO deadline off: only the bus failure acts
  c.rpdo_timeout_ms = 0;
  return c;
}

BackendSample cycle(CanDriveBackend& b, double torque, bool enabled) {
  b.measure();
  b.apply(torque, enabled);
  b.advance();
  std::this_thread::sleep_for(std::chrono::microseconds(500));
  return b.measure();
}

// Cycles until `done` or `max` cycles; the cycles it took, -1 if never.
int until(CanDriveBackend& b, double torque, bool enabled, int max, const std::function<bool(const BackendSample&)>& done) {
  for (int i = 0; i < max; ++i)
    if (done(cycle(b, torque, enabled))) return i + 1;
  return -1;
}

void enableAndPush(CanDriveBackend& b, Bench& bench) {
  ASSERT_GT(until(b, 1.0, true, 200, [&](const BackendSample&) { return bench.applied.load() == kTorquePm; }), 0)
      << "the drive never applied the torque";
}

bool heartbeatText(const BackendSample& s) { return std::strstr(s.fault_text, "the master's heartbeat thread") != nullptr; }

// What both failures share: FAULT_DRIVE with the cause's text from the first cycle after the heartbeat thread
// met the failure, on every cycle while it lasts (the node keeping its enable wish), the drive's torque zero at
// the drive within the master's fastest reaction (the fault seen in the cycle of SYNC k, the disabling RPDO applied
// at SYNC k + 1), and never back while the failure lasts. Returns [ms] from the failure to zero torque at the drive.
double failureTakesTheTorqueOff(CanDriveBackend& b, Bench& bench, const char* expected_text,
                                const std::function<void()>& fail) {
  const double t_fail = now();
  fail();
  BackendSample s;
  int n = 0;
  std::uint64_t sync_at_fault = 0;
  for (; n < 2000; ++n) {
    s = cycle(b, 1.0, true);
    if (s.fault_bits & fault::kDrive) {
      sync_at_fault = bench.syncs.load();
      break;
    }
    EXPECT_EQ(bench.applied.load(), kTorquePm) << "the torque went off without a fault, cycle " << n;
  }
  EXPECT_LT(n, 2000) << "no FAULT_DRIVE 2000 cycles after the heartbeat connection failed";
  // A closed connection may first show as the send that failed ("could not send"), the heartbeat thread seeing
  // the close a few ms later ("lost its connection"): both true (a fresh-clone CI run met the first). The
  // failure's own text within 20 cycles, then kept (below).
  EXPECT_TRUE(heartbeatText(s)) << s.fault_text;
  for (int i = 0; i < 20 && std::strstr(s.fault_text, expected_text) == nullptr; ++i) s = cycle(b, 1.0, true);
  EXPECT_NE(std::strstr(s.fault_text, expected_text), nullptr) << s.fault_text;
  EXPECT_NE(std::strstr(s.fault_text, bench.iface().c_str()), nullptr) << "the bus is named: " << s.fault_text;
  EXPECT_NE(std::strstr(b.diagnostics().fault_text, expected_text), nullptr) << "loud on /diagnostics too";
  // The fault and its text stay on every cycle while the failure lasts (300 cycles and 0.45 s, more than the
  // drive's 300 ms consumer time), the node keeping its old enable wish; the drive's torque is zero and stays zero.
  const double t_fault = now();
  for (int i = 0; i < 300 || now() - t_fault < 0.45; ++i) {
    s = cycle(b, 1.0, true);
    EXPECT_NE(s.fault_bits & fault::kDrive, 0u) << "cycle " << i << " after the fault: " << s.fault_text;
    EXPECT_TRUE(heartbeatText(s)) << "cycle " << i << " after the fault, the cause's text replaced: " << s.fault_text;
    if (i >= 2) {
      EXPECT_EQ(bench.applied.load(), 0) << "cycle " << i << " after the fault";
    }
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_NE(bench.zero_sync.load(), 0u);
  EXPECT_LE(bench.zero_sync.load(), sync_at_fault + 1) << "the torque at the drive went to 0 at SYNC "
                                                      << bench.zero_sync.load() << ", the fault was seen at SYNC "
                                                      << sync_at_fault;
  EXPECT_NE(bench.state.load(), static_cast<int>(DriveState::kOperationEnabled));
  EXPECT_GE(bench.master_losses.load(), 1u) << "the drive's consumer of the master heartbeat never fired";
  return (bench.zero_at.load() - t_fail) * 1e3;
}

// Recovery of a heartbeat connection that is gone for good: restart the hardware node (a new backend, a new
// connection); it starts disabled and one enable brings the torque back at the drive.
void restartRecovers(Bench& bench) {
  CanDriveBackend b2(configFor(bench.iface()));
  for (int i = 0; i < 20; ++i) {
    const BackendSample s = cycle(b2, 0.0, false);
    EXPECT_EQ(s.fault_bits & fault::kDrive, 0u) << s.fault_text;
  }
  EXPECT_EQ(bench.applied.load(), 0);
  enableAndPush(b2, bench);
  EXPECT_EQ(cycle(b2, 1.0, true).fault_bits & fault::kDrive, 0u);
}

campaign::Row row(const std::string& id, const std::string& fault, double ms, std::int64_t bound_ms) {
  campaign::Row r;
  r.id = id;
  r.fault = fault;
  r.backend = "can";
  r.layout = "core";
  r.injected = "the heartbeat thread's own connection to the bus (a relay in front of the hub)";
  r.cycles_to_zero_torque = static_cast<std::int64_t>(std::ceil(ms - 1e-6));
  r.bound_cycles = bound_ms;  // [ms] = cycles at 1 kHz
  r.deterministic = false;
  r.latched = true;
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  r.test = std::string("gtest ") + t->test_suite_name() + "." + t->name();
  return r;
}

void record(const campaign::Row& r) {
  EXPECT_LE(*r.cycles_to_zero_torque, r.bound_cycles) << r.id;
  std::printf("fault campaign row %s: %lld ms to zero torque at the drive (bound %lld)\n", r.id.c_str(),
              static_cast<long long>(*r.cycles_to_zero_torque), static_cast<long long>(r.bound_cycles));
  const std::string err = campaign::writeCampaignRow(r);
  EXPECT_TRUE(err.empty()) << err;
}

TEST(HeartbeatBusFailure, AClosedHeartbeatConnectionIsADriveFaultFromTheNextCycleAndTheTorqueGoesOffAtTheDrive) {
  Bench bench;
  {
    CanDriveBackend b(configFor(bench.iface()));
    ASSERT_EQ(bench.relay().connections(), 2u) << "the loop's connection, then the heartbeat thread's";
    enableAndPush(b, bench);
    const double ms = failureTakesTheTorqueOff(b, bench, "the master's heartbeat thread lost its connection on unix:",
                                               [&] { bench.relay().close(1); });
    // Bound: the thread's 5 ms poll + 2 cycles, with room for a loaded 2-core host.
    campaign::Row r = row("heartbeat_bus_closed", "the master heartbeat thread's bus connection closed [real time: cycles = ms at 1 kHz]", ms, 100);
    r.detected_by = "CanDriveBackend (the heartbeat thread reads end of file): FAULT_DRIVE 'the master's heartbeat "
                    "thread lost its connection on ...' from the next cycle, the drive disabled over the loop's "
                    "connection; the drive's 0x1016 consumer 300 ms later";
    r.recovery = "restart the hardware node (a new connection), then hw/enable true";
    record(r);
  }
  restartRecovers(bench);
}

TEST(HeartbeatBusFailure, RefusedHeartbeatsAreADriveFaultWhileTheyLastAndTheTorqueGoesOffAtTheDrive) {
  Bench bench;
  {
    CanDriveBackend b(configFor(bench.iface()));
    ASSERT_EQ(bench.relay().connections(), 2u) << "the loop's connection, then the heartbeat thread's";
    enableAndPush(b, bench);
    const double ms = failureTakesTheTorqueOff(b, bench, "the master's heartbeat thread could not send on unix:",
                                               [&] { bench.relay().refuse(1); });
    EXPECT_GE(b.diagnostics().heartbeat_send_failures, 5u) << "every heartbeat refused is counted";
    // Bound: a refusal is met at the next heartbeat (every 50 ms) + the 5 ms poll + 2 cycles, with room for load.
    campaign::Row r = row("heartbeat_bus_refused", "the master heartbeat thread's bus refuses its heartbeats (EPIPE) [real time: cycles = ms at 1 kHz]", ms, 150);
    r.detected_by = "CanDriveBackend (a heartbeat the bus refused): FAULT_DRIVE 'the master's heartbeat thread could "
                    "not send on ...' on every cycle until one is sent again, the drive disabled over the loop's "
                    "connection; the drive's 0x1016 consumer 300 ms later";
    r.recovery = "a heartbeat sent again, then hw/enable true (a connection that stays broken: restart the hardware node)";
    record(r);
  }
  restartRecovers(bench);
}

// Threads of this process running SCHED_FIFO at `priority` (from /proc/self/task/*/stat: rt_priority, policy).
int fifoThreadsAt(int priority) {
  int n = 0;
  DIR* d = ::opendir("/proc/self/task");
  if (!d) return -1;
  while (dirent* e = ::readdir(d)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream in(std::string("/proc/self/task/") + e->d_name + "/stat");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t close_paren = text.rfind(')');
    if (close_paren == std::string::npos) continue;
    std::istringstream fields(text.substr(close_paren + 2));  // field 3 (state) onwards
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    if (f.size() < 39) continue;
    const int rt_priority = std::stoi(f[40 - 3]), policy = std::stoi(f[41 - 3]);
    if (policy == SCHED_FIFO && rt_priority == priority) ++n;
  }
  ::closedir(d);
  return n;
}

// The node gives the backend the loop's realtime_priority (hardware_nodelet.cpp: heartbeat_priority, 0 in
// lockstep); the backend's heartbeat thread runs SCHED_FIFO at exactly that priority, and a refusal is reported.
TEST(HeartbeatBusFailure, TheHeartbeatThreadRunsAtTheLoopsPriorityAndARefusalIsShown) {
  int rights = 0;
  std::thread probe([&] {
    sched_param sp{};
    sp.sched_priority = 1;
    rights = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  });
  probe.join();
  if (rights == EPERM) GTEST_SKIP() << "no SCHED_FIFO rights on this machine (the refusal path is tested below)";
  Bench bench;
  ASSERT_EQ(fifoThreadsAt(37), 0);
  {
    CanDriveBackendConfig c = configFor(bench.iface());
    c.heartbeat_priority = 37;
    CanDriveBackend b(c);
    enableAndPush(b, bench);
    EXPECT_EQ(fifoThreadsAt(37), 1) << "the heartbeat thread is not SCHED_FIFO at the loop's priority 37";
    EXPECT_EQ(b.diagnostics().heartbeat_priority_error, 0);
  }
  {
    CanDriveBackend b(configFor(bench.iface()));  // heartbeat_priority 0: the loop not real time (lockstep)
    enableAndPush(b, bench);
    int fifo = 0;
    for (int p = 1; p <= 99; ++p) fifo += fifoThreadsAt(p);
    EXPECT_EQ(fifo, 0) << "a SCHED_FIFO thread although the loop is not real time";
  }
  {
    CanDriveBackendConfig c = configFor(bench.iface());
    c.heartbeat_priority = 100;  // beyond SCHED_FIFO's range: refused by the kernel
    CanDriveBackend b(c);
    enableAndPush(b, bench);  // the heartbeat runs on at normal priority
    EXPECT_EQ(b.diagnostics().heartbeat_priority_error, EINVAL) << "the refusal is shown on /diagnostics";
  }
}

}  // namespace
}  // namespace active_yoke
