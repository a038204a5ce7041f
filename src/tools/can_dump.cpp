// can_dump unix:<path> | can0: prints every frame in can-utils' `candump -L` log format,
//   (1765000000.000123) can0 181#0A00F4010000
// one line per frame (error frames included), flushed per line, so python-can's CanutilsLogReader and
// can-utils' canplayer read what it writes. Stops at SIGINT/SIGTERM, after --count frames, or when the hub
// goes away.
#include <csignal>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/candump.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  namespace can = active_yoke::can;
  CLI::App app{"Print CAN traffic as candump -L log lines"};
  std::string where;
  std::string label;
  long count = 0;
  app.add_option("can_interface", where, "unix:<path> of a can_hub, or a SocketCAN interface such as can0")
      ->required();
  app.add_option("--label", label, "interface name written in each line (default: the interface, 'hub0' for unix:)");
  app.add_option("--count", count, "stop after this many frames (0: never) [frames]");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    can::CanTransport port = can::CanTransport::open(where);
    if (label.empty()) label = port.isSocketCan() ? where : "hub0";
    if (label.find(' ') != std::string::npos) throw std::invalid_argument("--label must not contain spaces");
    long printed = 0;
    char line[can::kCandumpLogChars + 32];
    while (!g_stop && (count == 0 || printed < count)) {
      if (!port.waitReadable(200)) continue;
      can::CanFrame f;
      std::int64_t t = 0;
      const can::ReceiveResult r = port.receive(f, &t);
      if (r == can::ReceiveResult::kClosed) break;
      if (r != can::ReceiveResult::kFrame) continue;
      if (can::formatCandumpLog(f, t, label.c_str(), line, sizeof line) > 0) {
        std::fputs(line, stdout);
        std::fputc('\n', stdout);
        std::fflush(stdout);
        ++printed;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_dump: %s\n", e.what());
    return 1;
  }
  return 0;
}
