// Issue 18 (minor): the launch files load YAML through the checking loader. A node whose configuration tree came
// from `rosparam load` parses the file the launch names (`<tree>_file`) itself: a duplicate key in it, or a key in
// the tree that the file lacks (left on a persistent master by an earlier launch), stops it at start-up naming
// the key. The test starts the plain `monitor` node itself (the lightest node that loads the yoke configuration),
// so it has the exit status and the whole output.
#include "suite_fixture.h"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <time.h>

#include <cstring>
#include <filesystem>

extern char** environ;

using namespace active_yoke::rostest;

namespace {

double monotonicNow() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct NodeRun {
  bool exited = false;  // within the time given
  int code = -1;
  std::string out;  // stdout and stderr
};

// Runs the plain node `node` (next to this test's executable) in namespace `ns` for at most `timeout` seconds.
NodeRun runNode(const std::string& node, const std::string& ns, double timeout, const std::vector<std::string>& args = {}) {
  const std::string exe = (std::filesystem::read_symlink("/proc/self/exe").parent_path() / node).string();
  std::vector<std::string> a{exe, "__name:=" + node, "__ns:=/" + ns};
  a.insert(a.end(), args.begin(), args.end());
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
  NodeRun r;
  if (rc != 0) {
    r.out = "posix_spawn " + exe + " failed: " + std::strerror(rc);
    ::close(fds[0]);
    return r;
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
    r.out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  for (const double end = monotonicNow() + 0.5; monotonicNow() < end;) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      r.exited = true;
      r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return r;
    }
    ::usleep(10000);
  }
  ::kill(pid, SIGINT);
  for (const double end = monotonicNow() + 5.0; monotonicNow() < end && ::waitpid(pid, &status, WNOHANG) != pid;)
    ::usleep(10000);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, WNOHANG);
  return r;
}

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

}  // namespace

TEST(ConfigLoading, ADuplicateKeyInTheLaunchedFileStopsTheNodeNamingTheKey) {
  const NodeRun r = runNode("monitor", "dup", 30.0);
  ASSERT_TRUE(r.exited) << r.out;
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "/dup/yoke_config_file")) << r.out;
  EXPECT_TRUE(has(r.out, "key 'torque_limit' appears twice")) << r.out;
}

TEST(ConfigLoading, AKeyLeftOnThePersistentMasterByAnEarlierLaunchStopsTheNodeNamingTheKey) {
  // What an earlier launch with another file (one that set fade_in_time) left behind: rosparam load never deletes.
  ros::param::set("/stale/yoke_config/fade_in_time", 5.0);
  const NodeRun r = runNode("monitor", "stale", 30.0);
  ASSERT_TRUE(r.exited) << r.out;
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "/stale/yoke_config/fade_in_time: on the parameter server but not in")) << r.out;
  EXPECT_TRUE(has(r.out, "yoke_minimal.yaml")) << r.out;
}

TEST(ConfigLoading, TheSameFileWithNothingStaleRuns) {
  const NodeRun r = runNode("monitor", "clean", 3.0);
  EXPECT_FALSE(r.exited) << "exit " << r.code << ":\n" << r.out;
  EXPECT_FALSE(has(r.out, "on the parameter server but not in")) << r.out;
}

// Issue 18 item 7: a start-up smoothing_time of 0 is refused as a live one is (the controller's ~smoothing_time
// had a floor of 0 while yoke.yaml's has the live floor kMinLiveSmoothingTime).
TEST(ConfigLoading, AControllerStartUpSmoothingTimeOfZeroIsRefused) {
  const NodeRun r = runNode("controller", "smooth", 30.0, {"_smoothing_time:=0.0"});
  ASSERT_TRUE(r.exited) << r.out;
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "/smooth/controller/smoothing_time")) << r.out;
  EXPECT_TRUE(has(r.out, "0.05")) << r.out;
}

ACTIVE_YOKE_ROSTEST_MAIN("config_loading_test")
