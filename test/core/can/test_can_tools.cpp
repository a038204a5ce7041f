// The can_hub and can_dump programs end to end: a hub process, a can_dump process writing a log, frames sent
// by this test through the hub; the log is then read back by python-can's CanutilsLogReader (Debian's
// python3-can, /usr/bin/python3) and by our own parser, and both must give exactly the frames sent.
#include <gtest/gtest.h>

#include <linux/can/error.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/error_frame.h"

extern char** environ;

namespace active_yoke {
namespace can {
namespace {

pid_t spawn(const std::vector<std::string>& args, const std::string& stdout_file = "") {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!stdout_file.empty()) {
    posix_spawn_file_actions_addopen(&actions, 1, stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int stopAndWait(pid_t pid) {
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

std::vector<std::string> lines(const std::string& file) {
  std::vector<std::string> out;
  std::ifstream in(file);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> run(const std::string& command) {
  std::vector<std::string> out;
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) {
    std::string l(buf);
    if (!l.empty() && l.back() == '\n') l.pop_back();
    out.push_back(l);
  }
  EXPECT_EQ(::pclose(p), 0) << command;
  return out;
}

TEST(CanTools, CanDumpLogIsReadByPythonCan) {
  const std::string tag = std::to_string(::getpid());
  const std::string sock = "/tmp/active_yoke_test_tools_" + tag + ".sock";
  const std::string log = "/tmp/active_yoke_test_tools_" + tag + ".log";
  const pid_t hub = spawn({CAN_HUB_BIN, "unix:" + sock});
  ASSERT_GT(hub, 0);
  CanTransport sender;
  for (int i = 0; i < 200 && !sender.isOpen(); ++i) {
    try {
      sender = CanTransport::open("unix:" + sock);
    } catch (const std::exception&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ASSERT_TRUE(sender.isOpen());
  const pid_t dump = spawn({CAN_DUMP_BIN, "unix:" + sock}, log);
  ASSERT_GT(dump, 0);
  // Until can_dump is attached, probe frames get lost; the first one it prints marks the start.
  const CanFrame probe = candumpFrame("7FF#");
  for (int i = 0; i < 300 && lines(log).empty(); ++i) {
    sender.send(probe);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_FALSE(lines(log).empty()) << "can_dump printed nothing";
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // the last probes in flight
  const std::size_t probes = lines(log).size();

  CanFrame ext = candumpFrame("12345678#DEADBEEF");
  const std::vector<CanFrame> frames = {candumpFrame("080#"),
                                        candumpFrame("181#0A00F4010000"),
                                        candumpFrame("601#2F6060000A000000"),
                                        candumpFrame("581#6060600000000000"),
                                        candumpFrame("701#R1"),
                                        ext,
                                        makeErrorFrame(CAN_ERR_BUSERROR | CAN_ERR_PROT),
                                        candumpFrame("77F#05")};
  for (const CanFrame& f : frames) ASSERT_TRUE(sender.send(f));
  for (int i = 0; i < 300 && lines(log).size() < probes + frames.size(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  stopAndWait(dump);
  stopAndWait(hub);
  const std::vector<std::string> written = lines(log);
  ASSERT_EQ(written.size(), probes + frames.size());

  // Our parser: every line well-formed, frames as sent, timestamps not decreasing.
  std::int64_t last = 0;
  for (std::size_t i = 0; i < written.size(); ++i) {
    CandumpRecord r;
    std::string error;
    ASSERT_TRUE(parseCandumpLog(written[i], r, &error)) << error;
    EXPECT_EQ(r.iface, "hub0");
    EXPECT_GE(r.timestamp_us, last);
    last = r.timestamp_us;
    if (i >= probes) {
      EXPECT_TRUE(sameFrame(r.frame, frames[i - probes])) << written[i];
    }
  }
  EXPECT_EQ(written[probes + 1].substr(written[probes + 1].find(')')), ") hub0 181#0A00F4010000");

  // python-can's reader.
  const std::vector<std::string> py =
      run("/usr/bin/python3 " ACTIVE_YOKE_SOURCE_DIR "/test/core/can/read_candump_log.py " + log);
  ASSERT_EQ(py.size(), written.size());
  const char* expected[] = {"080#", "181#0A00F4010000", "601#2F6060000A000000", "581#6060600000000000",
                            "701#R1", "12345678#DEADBEEF", "ERROR", "77F#05"};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string& l = py[probes + i];
    EXPECT_EQ(l.substr(l.rfind(' ') + 1), expected[i]) << l;
    // python-can builds error frames without their channel ("None"); every other message keeps it.
    EXPECT_NE(l.find(std::string(" ") + (i == 6 ? "None" : "hub0") + " "), std::string::npos) << l;
    // Same timestamp to the microsecond as the line we wrote.
    EXPECT_EQ(l.substr(0, l.find(' ')), written[probes + i].substr(1, written[probes + i].find(')') - 1)) << l;
  }
  ::unlink(log.c_str());
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
