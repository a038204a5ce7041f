// The console's recording control (issue 21): start and stop one recorded session, `rosbag record` of a fixed
// topic list into a fixed directory, as a child process. The smallest safe control over what the suite already
// offers (record.launch's `rosbag record`): a client chooses neither the file nor the topics (the bag is named by
// the UTC time of the start), at most one recording runs, stopping is SIGINT (rosbag closes the bag), and the
// recorder is a process of its own at normal priority that nothing in the loop waits for (in lockstep it is not
// a lockstep participant: a bag of a loaded machine may miss messages; record:=true records every cycle).
// POSIX only (posix_spawnp, kill, waitpid WNOHANG): nothing here blocks.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace active_yoke {
namespace bridge {

struct SessionRecordingOptions {
  std::string program = "rosbag";            // resolved on PATH
  std::vector<std::string> leading_args{"record", "--tcpnodelay", "-b", "512"};  // then -O <bag> <topics...>
  std::string directory;                     // where the bags go (created if missing)
  std::string prefix = "console_";           // bag name: <prefix>YYYYMMDD_HHMMSS.bag
  std::vector<std::string> topics;           // at least one
  std::vector<std::string> trailing_args;    // e.g. __name:=...
};

class SessionRecording {
 public:
  explicit SessionRecording(SessionRecordingOptions options);  // throws std::invalid_argument: no topics, no dir
  ~SessionRecording();                                          // SIGINT to a running recorder (not waited for)
  SessionRecording(const SessionRecording&) = delete;
  SessionRecording& operator=(const SessionRecording&) = delete;

  // Starts a recording named from `utc_seconds`; "" on success, else why not (one runs already, spawn failed).
  std::string start(long long utc_seconds);
  // SIGINT to the running recorder; "" on success, else why not (none runs).
  std::string stop();
  // Reaps an exited recorder (call it now and then); true when the state changed.
  bool poll();

  bool running() const { return pid_ > 0; }
  bool stopping() const { return stopping_; }
  const std::string& bag() const { return bag_; }  // the bag being written (or the last one)
  std::vector<std::string> commandLine(const std::string& bag) const;
  static std::string bagName(const std::string& prefix, long long utc_seconds);

 private:
  SessionRecordingOptions options_;
  pid_t pid_ = -1;
  bool stopping_ = false;
  std::string bag_;
};

}  // namespace bridge
}  // namespace active_yoke
