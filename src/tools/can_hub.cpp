// can_hub unix:<path>: a virtual CAN bus. Programs attach with can_interface "unix:<path>"; every frame one
// sends reaches every other attached program, in order, never back to its sender (core/can/can_hub.h).
// Runs until SIGINT/SIGTERM, then prints its counters.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "active_yoke/core/can/can_hub.h"
#include "active_yoke/core/util/realtime_priority.h"  // ROS-free: pthread only

namespace {
active_yoke::can::CanHub* g_hub = nullptr;
void onSignal(int) {
  if (g_hub != nullptr) g_hub->stop();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Virtual CAN bus over an AF_UNIX SOCK_SEQPACKET socket (one 16-byte struct can_frame per datagram)"};
  std::string where;
  std::size_t queue = 4096;
  app.add_option("bus", where, "unix:<path> of the socket to create")->required();
  app.add_option("--queue", queue, "frames kept for a peer that does not read, before its drops start [frames]");
  int priority = 0;
  app.add_option("--realtime-priority", priority,
                 "SCHED_FIFO priority of the hub (1-99; 0 = normal scheduling): in real time, the bus must not stall "
                 "behind a real-time master on a busy machine")
      ->check(CLI::Range(0, 99));
  // roslaunch appends __name:= and __log:= to a <node>'s command line: not ours to parse.
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i)
    if (std::strncmp(argv[i], "__", 2) != 0 || std::strstr(argv[i], ":=") == nullptr) args.push_back(argv[i]);
  argc = static_cast<int>(args.size());
  argv = args.data();
  CLI11_PARSE(app, argc, argv);
  const std::string prefix = "unix:";
  if (where.compare(0, prefix.size(), prefix) != 0) {
    std::fprintf(stderr, "can_hub: bus = '%s': expected unix:<path>\n", where.c_str());
    return 1;
  }
  try {
    active_yoke::can::CanHub hub(where.substr(prefix.size()), queue);
    g_hub = &hub;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::fprintf(stderr, "can_hub: listening on %s\n", hub.path().c_str());
    const std::string refused = active_yoke::setRealtimePriority(priority);
    if (!refused.empty())
      std::fprintf(stderr, "can_hub: cannot set SCHED_FIFO priority %d: %s (running at normal priority)\n", priority,
                   refused.c_str());
    hub.run();
    const auto& c = hub.counters();
    std::fprintf(stderr,
                 "can_hub: %llu frames in, %llu deliveries, %llu queued, %llu dropped, %llu malformed, %llu peers\n",
                 static_cast<unsigned long long>(c.frames_in), static_cast<unsigned long long>(c.deliveries),
                 static_cast<unsigned long long>(c.queued), static_cast<unsigned long long>(c.dropped),
                 static_cast<unsigned long long>(c.malformed), static_cast<unsigned long long>(c.peers_accepted));
    g_hub = nullptr;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_hub: %s\n", e.what());
    return 1;
  }
  return 0;
}
