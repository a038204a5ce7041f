// SCHED_FIFO and locked memory for the 1 kHz threads (hardware loop, the hardware's command thread, controller,
// monitor), so that the rest of a busy machine (recorder, coupling node, robot_state_publisher, a build) cannot
// delay them by tens of milliseconds, which the monitor rightly counts as deadline misses or a stale hardware.
// Without the right to them (no CAP_SYS_NICE / rtprio or memlock limit) the caller warns and runs normally.
#pragma once

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

namespace active_yoke {

// Names the calling thread for `top -H`, perf and scripts/loop_benchmark's per-thread CPU (which reads
// "<yoke>/..." as that yoke's stack); Linux keeps 15 characters.
inline void nameThisThread(const std::string& name) { pthread_setname_np(pthread_self(), name.substr(0, 15).c_str()); }

// "<yoke>/<role>" for the nodelet `node_name` (e.g. "/pilot/controller", "ctrl" -> "pilot/ctrl"); a nodelet at
// the root (the coupling node) gives `role` alone.
inline std::string threadName(const std::string& node_name, const std::string& role) {
  const std::size_t last = node_name.rfind('/');
  if (last == std::string::npos || last == 0) return role;
  const std::size_t before = node_name.rfind('/', last - 1);
  const std::size_t from = before == std::string::npos ? 0 : before + 1;
  return node_name.substr(from, last - from) + "/" + role;
}

// priority 0 = leave the thread as it is. Returns "" on success, else why it was refused.
inline std::string setRealtimePriority(int priority) {
  if (priority <= 0) return "";
  sched_param sp{};
  sp.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  return err ? std::string(std::strerror(err)) : std::string();
}

// Pins the calling thread to CPU `cpu` (-1 = leave it free). A yoke's 1 kHz threads on one CPU hand each other
// the cycle on that CPU: the controller runs as soon as the hardware loop sleeps, with no wake-up of another,
// idle CPU in between (on a virtual machine an idle vCPU halts, and waking it costs 0.1-2 ms: the deadline misses
// of docs/performance.md). Returns "" on success, else why it was refused (the thread stays free).
inline std::string pinThisThread(int cpu) {
  if (cpu < 0) return "";
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (cpu >= CPU_SETSIZE || sched_getaffinity(0, sizeof(allowed), &allowed) != 0 || !CPU_ISSET(cpu, &allowed))
    return "CPU " + std::to_string(cpu) + " is not one this process may run on (" +
           std::to_string(CPU_COUNT(&allowed)) + " allowed)";
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  const int err = pthread_setaffinity_np(pthread_self(), sizeof(one), &one);
  return err ? "CPU " + std::to_string(cpu) + ": " + std::strerror(err) : std::string();
}

// A PM QoS request on /dev/cpu_dma_latency, held while the object lives: the kernel keeps every CPU out of idle
// states whose exit latency exceeds `microseconds` (0: none deeper than polling or C1), as cyclictest does, so the
// loop's timer and the controller's wake-up do not wait for a CPU to leave a deep sleep. The kernel takes the
// smallest of all open requests and drops this one when the file is closed (also when the process dies).
// Needs write access to the device (root); without a cpuidle driver (some virtual machines) it changes nothing.
class CpuLatencyRequest {
 public:
  CpuLatencyRequest() = default;
  CpuLatencyRequest(const CpuLatencyRequest&) = delete;
  CpuLatencyRequest& operator=(const CpuLatencyRequest&) = delete;
  ~CpuLatencyRequest() { release(); }

  // Returns "" when the request is in force, else why not.
  std::string request(int microseconds) {
    release();
    fd_ = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) return std::string("/dev/cpu_dma_latency: ") + std::strerror(errno);
    const std::int32_t value = microseconds;
    if (::write(fd_, &value, sizeof(value)) != static_cast<ssize_t>(sizeof(value))) {
      const std::string why = std::string("/dev/cpu_dma_latency: ") + std::strerror(errno);
      release();
      return why;
    }
    return "";
  }

  void release() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

// Locks the process's pages in RAM (once per process: nodelets share their manager's), so a page fault on the
// control path never waits for the disk. MCL_ONFAULT locks pages as they are touched instead of every thread's
// whole 8 MiB stack at once. Returns "" on success or when already locked, else why it was refused.
inline std::string lockProcessMemory() {
  static std::atomic<int> result{-1};  // -1 not tried, else errno (0 = locked)
  int expected = -1;
  if (result.load() < 0) {
    int flags = MCL_CURRENT | MCL_FUTURE;
#ifdef MCL_ONFAULT
    flags |= MCL_ONFAULT;
#endif
    const int err = mlockall(flags) == 0 ? 0 : errno;
    result.compare_exchange_strong(expected, err);
  }
  const int err = result.load();
  return err == 0 ? std::string() : std::string(std::strerror(err));
}

// Touches `bytes` of the calling thread's stack so its first deep call in the loop does not page-fault.
inline void prefaultStack(std::size_t bytes = 64 * 1024) {
  volatile unsigned char buffer[64 * 1024];
  const std::size_t n = bytes < sizeof(buffer) ? bytes : sizeof(buffer);
  for (std::size_t i = 0; i < n; i += 4096) buffer[i] = 0;
}

// What a 1 kHz thread does first: SCHED_FIFO `priority` and, when it is > 0, the process's memory locked and
// this stack pre-faulted; pinned to `cpu` (-1 = free). Returns "" when all of it held, else what was refused
// ("; "-separated); what was refused leaves the thread as it was in that respect.
inline std::string enterRealtime(int priority, int cpu) {
  std::string refused = setRealtimePriority(priority);
  const auto add = [&refused](const char* what, const std::string& why) {
    if (!why.empty()) refused += (refused.empty() ? "" : "; ") + std::string(what) + why;
  };
  add("not pinned: ", pinThisThread(cpu));
  if (priority > 0) {
    add("mlockall: ", lockProcessMemory());
    prefaultStack();
  }
  return refused;
}

}  // namespace active_yoke
