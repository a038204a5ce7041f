// The console's recording control (core/bridge/session_recording.h) with a fake recorder: a shell script that
// writes its command line to a file and exits on SIGINT, as `rosbag record` closes its bag and exits.
#include <gtest/gtest.h>

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "active_yoke/core/bridge/session_recording.h"

using namespace active_yoke::bridge;

namespace {

std::string tempDir() {
  char pattern[] = "/tmp/test_bridge_recording_XXXXXX";
  const char* d = mkdtemp(pattern);
  if (!d) throw std::runtime_error("mkdtemp failed");
  return d;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Waits (a bound on the wait, not a margin the test needs) until `done`.
template <class F>
bool waitUntil(F done, double seconds = 10.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

struct FakeRecorder {
  std::string dir = tempDir();
  std::string script = dir + "/fake_rosbag";
  std::string args_file = dir + "/args";
  FakeRecorder() {
    std::ofstream s(script);
    // "ready" only once the trap is set: a SIGINT before it would end the shell without the "closed" line.
    s << "#!/bin/sh\ntrap 'echo closed >> " << args_file << "; exit 0' INT\necho \"$@\" > " << args_file
      << ".tmp\nmv " << args_file << ".tmp " << args_file << "\nwhile true; do sleep 0.05; done\n";
    s.close();
    chmod(script.c_str(), 0755);
  }
  SessionRecordingOptions options() const {
    SessionRecordingOptions o;
    o.program = script;
    o.directory = dir + "/bags/today";
    o.topics = {"/pilot/hw/state", "/rosout"};
    o.trailing_args = {"__name:=console_record"};
    return o;
  }
};

}  // namespace

TEST(SessionRecording, BagNamedByTheUtcTimeOfTheStart) {
  // 1700000000 s is 2023-11-14 22:13:20 UTC (date -u -d @1700000000).
  EXPECT_EQ(SessionRecording::bagName("console_", 1700000000), "console_20231114_221320.bag");
  EXPECT_EQ(SessionRecording::bagName("x_", 0), "x_19700101_000000.bag");
}

TEST(SessionRecording, CommandLineIsTheFixedOneWithTheBag) {
  SessionRecordingOptions o;
  o.directory = "/tmp/x";
  o.topics = {"/a", "/b"};
  o.trailing_args = {"__name:=r"};
  SessionRecording r(o);
  const std::vector<std::string> expected{"rosbag", "record", "--tcpnodelay", "-b", "512", "-O", "/tmp/x/f.bag",
                                          "/a", "/b", "__name:=r"};
  EXPECT_EQ(r.commandLine("/tmp/x/f.bag"), expected);
}

TEST(SessionRecording, RefusesOptionsWithoutTopicsOrDirectory) {
  SessionRecordingOptions o;
  o.directory = "/tmp/x";
  EXPECT_THROW(SessionRecording{o}, std::invalid_argument);
  o.topics = {"/a"};
  o.directory = "";
  EXPECT_THROW(SessionRecording{o}, std::invalid_argument);
}

TEST(SessionRecording, StartsOneRecorderStopsItWithSigintAndReapsIt) {
  FakeRecorder fake;
  SessionRecording r(fake.options());
  EXPECT_FALSE(r.running());
  EXPECT_EQ(r.stop(), "no recording runs");
  ASSERT_EQ(r.start(1700000000), "");
  EXPECT_TRUE(r.running());
  EXPECT_EQ(r.bag(), fake.dir + "/bags/today/console_20231114_221320.bag");
  ASSERT_TRUE(waitUntil([&] { return access(fake.args_file.c_str(), F_OK) == 0; })) << "the fake never ran";
  EXPECT_EQ(readFile(fake.args_file),
            "record --tcpnodelay -b 512 -O " + r.bag() + " /pilot/hw/state /rosout __name:=console_record\n");
  // A second start while one runs is refused and leaves the first alone.
  const std::string second = r.start(1700000100);
  EXPECT_NE(second.find("a recording runs already"), std::string::npos) << second;
  EXPECT_EQ(r.bag(), fake.dir + "/bags/today/console_20231114_221320.bag");
  EXPECT_FALSE(r.poll());  // still running: no change

  ASSERT_EQ(r.stop(), "");
  EXPECT_TRUE(r.stopping());
  ASSERT_TRUE(waitUntil([&] { return r.poll() || !r.running(); })) << "the recorder did not exit on SIGINT";
  EXPECT_FALSE(r.running());
  EXPECT_FALSE(r.stopping());
  EXPECT_NE(readFile(fake.args_file).find("closed"), std::string::npos) << "SIGINT, not SIGKILL: the bag is closed";
  // A new recording may start after the first ended.
  ASSERT_EQ(r.start(1700000200), "");
  EXPECT_EQ(r.bag(), fake.dir + "/bags/today/console_20231114_221640.bag");
  ASSERT_TRUE(waitUntil([&] { return readFile(fake.args_file).find("221640") != std::string::npos; }));
  ASSERT_EQ(r.stop(), "");
  ASSERT_TRUE(waitUntil([&] { return r.poll() || !r.running(); }));
}

TEST(SessionRecording, AProgramThatIsNotThereIsNamed) {
  FakeRecorder fake;
  SessionRecordingOptions o = fake.options();
  o.program = "no_such_recorder_active_yoke";
  SessionRecording r(o);
  const std::string why = r.start(0);
  EXPECT_NE(why.find("could not start no_such_recorder_active_yoke"), std::string::npos) << why;
  EXPECT_FALSE(r.running());
}
