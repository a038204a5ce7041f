// Issue 18 (minor): a recorder exception (disk full) does not take the shared manager down; see
// recorder_disk_full.test. The manager is this test's child, so its survival and the file-size limit are the
// test's own: the limit is set in the child between fork and exec.
#include "suite_fixture.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <diagnostic_msgs/DiagnosticArray.h>

#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {

constexpr rlim_t kFileLimit = 64 * 1024;  // [bytes]

// /yokes_manager, with the file-size limit and SIGXFSZ ignored (kept across exec): a write past the limit fails.
pid_t startManager() {
  const std::string exe = (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "yoke_manager").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const rlimit limit{kFileLimit, kFileLimit};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::signal(SIGXFSZ, SIG_IGN);
    ::execl(exe.c_str(), exe.c_str(), "__name:=yokes_manager", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

bool alive(pid_t pid) { return ::waitpid(pid, nullptr, WNOHANG) == 0; }

// The recorder's status in the newest /diagnostics array that has it: level and message.
bool recorderStatus(const Recorder<diagnostic_msgs::DiagnosticArray>& diag, int* level, std::string* message) {
  bool found = false;
  for (const auto& a : diag.snapshot())
    for (const auto& s : a->status)
      if (s.name.find("record") != std::string::npos && s.name.find("recorder") != std::string::npos) {
        *level = s.level;
        *message = s.message;
        found = true;
      }
  return found;
}

}  // namespace

TEST(RecorderDiskFull, AFailedBagWriteStopsTheRecordingNotTheSharedManagerAndIsReported) {
  const pid_t manager = startManager();
  ASSERT_GT(manager, 0);
  ros::NodeHandle nh;
  Recorder<YokeState> state(nh, "/pilot/hw/state");
  Recorder<diagnostic_msgs::DiagnosticArray> diag(nh, "/diagnostics");
  ASSERT_TRUE(waitUntil([&] { return !state.snapshot().empty(); }, kStartTimeout)) << "no pilot/hw/state";
  int level = -1;
  std::string message;
  ASSERT_TRUE(waitUntil([&] {
    return recorderStatus(diag, &level, &message) && level == diagnostic_msgs::DiagnosticStatus::ERROR;
  }, 30.0)) << "the recorder never reported a failed write (last: level " << level << ", '" << message << "')";
  std::printf("recorder: %s\n", message.c_str());
  EXPECT_NE(message.find("recording stopped: writing the bag failed"), std::string::npos) << message;
  EXPECT_TRUE(alive(manager)) << "the shared manager died with the recorder's exception";
  // The loop in the same process goes on: hw/state keeps coming, a second later too.
  const std::uint64_t cycle0 = state.snapshot().back()->cycle;
  ros::WallDuration(1.0).sleep();
  const std::uint64_t cycle1 = state.snapshot().back()->cycle;
  std::printf("pilot cycles after the failure: %llu -> %llu in 1 s\n", static_cast<unsigned long long>(cycle0),
              static_cast<unsigned long long>(cycle1));
  EXPECT_GT(cycle1, cycle0 + 200) << "the pilot's loop stopped after the recorder failed";
  EXPECT_TRUE(alive(manager));
  bool recording = true;
  EXPECT_TRUE(waitUntil([&] { return ros::param::get("/record/recording", recording) && !recording; }, 5.0))
      << "~recording still true";
  EXPECT_LE(std::filesystem::file_size("/tmp/active_yoke_cansafe2_recorder_disk_full.bag"), kFileLimit);
  ::kill(manager, SIGINT);
  for (int i = 0; i < 500 && alive(manager); ++i) ::usleep(10000);
  if (alive(manager)) ::kill(manager, SIGKILL);
  ::waitpid(manager, nullptr, 0);
  std::remove("/tmp/active_yoke_cansafe2_recorder_disk_full.bag");
}

ACTIVE_YOKE_ROSTEST_MAIN("recorder_disk_full_test")
