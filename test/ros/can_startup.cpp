// Issue 10: a start-up that cannot configure the drive exits naming the node ID, the object (index:subindex)
// and the abort text or the timeout, and never enables the drive. The test starts the plain hardware node
// itself (after its bus spy listens), so it has the exit status and the whole stderr, and every frame of the
// start-up on the bus.
#include "suite_fixture.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/nmt.h"
#include "can_spy.h"

extern char** environ;

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {

struct Exit {
  bool exited = false;  // within the timeout
  int code = -1;
  std::string err;  // stdout and stderr
};

// Runs the plain `hardware` node (next to this test's executable) on yoke `yoke`'s bus of bench.yaml.
Exit runHardware(const std::string& yoke, const std::string& bench, double timeout) {
  const std::string exe = (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "hardware").string();
  std::vector<std::string> a{exe, "__name:=hardware", "__ns:=/" + yoke, "_backend:=can", "_yoke:=" + yoke,
                             "_bench_config_file:=" + bench, "_auto_enable:=true"};
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  int fds[2];
  if (::pipe(fds) != 0) return {};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[1]);
  Exit e;
  if (rc != 0) {
    e.err = "posix_spawn " + exe + " failed: " + std::strerror(rc);
    ::close(fds[0]);
    return e;
  }
  const double until = monotonicNow() + timeout;
  char buf[4096];
  for (;;) {
    pollfd p{fds[0], POLLIN, 0};
    const double left = until - monotonicNow();
    if (left <= 0.0) break;
    if (::poll(&p, 1, static_cast<int>(left * 1000) + 1) <= 0) continue;
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n <= 0) break;  // EOF: the node closed its output (exited)
    e.err.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (monotonicNow() < until + 1.0) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      e.exited = true;
      e.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return e;
    }
    ::usleep(10000);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return e;
}

// What the bus shows of drive node 1 and its master: was the drive ever told or seen to run?
struct DriveOnTheBus {
  int nmt_starts = 0;        // NMT start for node 1 or all
  int rpdos = 0;             // any RPDO1 of node 1 (controlword, target torque)
  int operational_beats = 0; // the drive's heartbeat reporting NMT operational
  int beats = 0;             // the drive's heartbeats
  int sdo_requests = 0;      // requests to node 1 (0x601), aborts not counted
  int sdo_aborts = 0;        // client aborts to node 1 (0x601, command 0x80)
};
DriveOnTheBus examine(const std::vector<SpiedFrame>& frames) {
  DriveOnTheBus d;
  for (const auto& x : frames) {
    const std::uint32_t id = can::frameId(x.f);
    if (id == can::kNmtCobId && x.f.len == 2 && x.f.data[0] == 0x01 && (x.f.data[1] == 0 || x.f.data[1] == 1))
      ++d.nmt_starts;
    if (id == can::rpdoCobId(1, 1)) ++d.rpdos;
    if (id == can::sdoRequestCobId(1)) ++(x.f.data[0] == 0x80 ? d.sdo_aborts : d.sdo_requests);
    std::uint8_t node = 0;
    can::NmtState st;
    if (can::decodeHeartbeat(x.f, node, st) && node == 1) {
      ++d.beats;
      if (st == can::NmtState::kOperational) ++d.operational_beats;
    }
  }
  return d;
}

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

std::string benchFile() {
  std::string b;
  ros::NodeHandle("~").getParam("bench_config_file", b);
  return b;
}

}  // namespace

TEST(CanStartup, SdoAbortExitsNamingNodeObjectAndAbortTextAndNeverEnablesTheDrive) {
  CanSpy spy("unix:/tmp/active_yoke_rt_sdoabort.can");
  ASSERT_TRUE(waitUntil([&] { return examine(spy.snapshot()).beats > 0; }, kStartTimeout)) << "no drive on the bus";
  const Exit e = runHardware("sdoabort", benchFile(), 60.0);
  ASSERT_TRUE(e.exited) << "the hardware node did not exit within 60 s:\n" << e.err;
  EXPECT_NE(e.code, 0) << e.err;
  EXPECT_TRUE(has(e.err, "node 1")) << e.err;
  EXPECT_TRUE(has(e.err, "0x6060:00")) << e.err;
  EXPECT_TRUE(has(e.err, "0x06090030 invalid value for parameter")) << e.err;
  EXPECT_TRUE(has(e.err, "the drive was not enabled")) << e.err;
  ros::WallDuration(0.3).sleep();  // drive heartbeats after the exit
  const DriveOnTheBus d = examine(spy.snapshot());
  EXPECT_EQ(d.sdo_requests, 2) << "the identity read 0x1000:00 (issue 18), then 0x6060:00 (bench_rostest.yaml has no "
                                  "drive-model writes before it), and no more";
  EXPECT_EQ(d.nmt_starts, 0);
  EXPECT_EQ(d.rpdos, 0);
  EXPECT_EQ(d.operational_beats, 0);
  // Asked on the bus: the drive is still switch on disabled.
  const auto sw = spy.upload(1, 0x6041, 0);
  ASSERT_TRUE(sw.has_value()) << "no SDO answer from the drive for 0x6041";
  EXPECT_EQ(can::driveStateFromStatusword(static_cast<std::uint16_t>(*sw)), can::DriveState::kSwitchOnDisabled)
      << "statusword 0x" << std::hex << *sw;
}

TEST(CanStartup, SdoSilenceExitsNamingNodeObjectAndTimeoutAndNeverEnablesTheDrive) {
  CanSpy spy("unix:/tmp/active_yoke_rt_sdosilence.can");
  ASSERT_TRUE(waitUntil([&] { return examine(spy.snapshot()).beats > 0; }, kStartTimeout)) << "no drive on the bus";
  const Exit e = runHardware("sdosilence", benchFile(), 60.0);
  ASSERT_TRUE(e.exited) << "the hardware node did not exit within 60 s:\n" << e.err;
  EXPECT_NE(e.code, 0) << e.err;
  EXPECT_TRUE(has(e.err, "node 1")) << e.err;
  EXPECT_TRUE(has(e.err, "0x1000:00")) << e.err;  // the first request: the identity read (issue 18)
  EXPECT_TRUE(has(e.err, "timed out")) << e.err;
  EXPECT_TRUE(has(e.err, "the drive was not enabled")) << e.err;
  ros::WallDuration(0.3).sleep();
  const DriveOnTheBus d = examine(spy.snapshot());
  EXPECT_EQ(d.sdo_requests, 1) << "one request, then the timeout; no further write";
  EXPECT_EQ(d.sdo_aborts, 1) << "the client's abort 0x05040000 (SDO protocol timed out)";
  EXPECT_EQ(d.nmt_starts, 0);
  EXPECT_EQ(d.rpdos, 0);
  EXPECT_EQ(d.operational_beats, 0);
}

ACTIVE_YOKE_ROSTEST_MAIN("can_startup_test")
