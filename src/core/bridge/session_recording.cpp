// The console's recording control: see include/active_yoke/core/bridge/session_recording.h.
#include "active_yoke/core/bridge/session_recording.h"

#include <signal.h>
#include <sched.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

extern char** environ;

namespace active_yoke {
namespace bridge {

namespace {
void makeDirectories(const std::string& dir) {
  for (std::size_t i = 1; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') ::mkdir(dir.substr(0, i).c_str(), 0755);  // EEXIST is fine
  }
}
}  // namespace

SessionRecording::SessionRecording(SessionRecordingOptions options) : options_(std::move(options)) {
  if (options_.topics.empty()) throw std::invalid_argument("session recording: no topics to record");
  if (options_.directory.empty()) throw std::invalid_argument("session recording: no directory for the bags");
}

SessionRecording::~SessionRecording() {
  if (pid_ > 0) ::kill(pid_, SIGINT);
}

std::string SessionRecording::bagName(const std::string& prefix, long long utc_seconds) {
  const std::time_t t = static_cast<std::time_t>(utc_seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%d_%H%M%S", &tm);
  return prefix + text + ".bag";
}

std::vector<std::string> SessionRecording::commandLine(const std::string& bag) const {
  std::vector<std::string> argv{options_.program};
  argv.insert(argv.end(), options_.leading_args.begin(), options_.leading_args.end());
  argv.push_back("-O");
  argv.push_back(bag);
  argv.insert(argv.end(), options_.topics.begin(), options_.topics.end());
  argv.insert(argv.end(), options_.trailing_args.begin(), options_.trailing_args.end());
  return argv;
}

std::string SessionRecording::start(long long utc_seconds) {
  poll();
  if (pid_ > 0) return "a recording runs already (" + bag_ + ")";
  makeDirectories(options_.directory);
  const std::string bag = options_.directory + "/" + bagName(options_.prefix, utc_seconds);
  std::vector<std::string> args = commandLine(bag);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  pid_t pid = -1;
  // At normal scheduling whatever thread asks (the bridge may run in the yokes' real-time manager): a recorder
  // inheriting SCHED_FIFO would compete with the loops.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sched_param normal{};
  posix_spawnattr_setschedpolicy(&attr, SCHED_OTHER);
  posix_spawnattr_setschedparam(&attr, &normal);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSCHEDULER);
  const int rc = ::posix_spawnp(&pid, argv[0], nullptr, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) return "could not start " + options_.program + ": " + std::strerror(rc);
  pid_ = pid;
  stopping_ = false;
  bag_ = bag;
  return "";
}

std::string SessionRecording::stop() {
  poll();
  if (pid_ <= 0) return "no recording runs";
  if (::kill(pid_, SIGINT) != 0) return std::string("could not stop the recorder: ") + std::strerror(errno);
  stopping_ = true;
  return "";
}

bool SessionRecording::poll() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == 0) return false;  // still running
  pid_ = -1;
  stopping_ = false;
  return true;
}

}  // namespace bridge
}  // namespace active_yoke
