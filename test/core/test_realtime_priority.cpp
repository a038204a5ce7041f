// The real-time helpers of the nodes (realtime_priority.h) against what the kernel reports back: the affinity a
// pinned thread ends with, the CPU it then runs on, and the value /dev/cpu_dma_latency reads while a request is
// held. No ROS master.
#include "active_yoke/core/util/realtime_priority.h"

#include <sched.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

namespace active_yoke {
namespace {

cpu_set_t affinityOfThisThread() {
  cpu_set_t set;
  CPU_ZERO(&set);
  pthread_getaffinity_np(pthread_self(), sizeof(set), &set);
  return set;
}

int firstAllowedCpu() {
  const cpu_set_t set = affinityOfThisThread();
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) return c;
  return -1;
}

TEST(PinThisThread, PinsToTheOneCpuAsked) {
  const int cpu = firstAllowedCpu();
  ASSERT_GE(cpu, 0);
  std::thread t([cpu] {
    ASSERT_EQ(pinThisThread(cpu), "");
    const cpu_set_t set = affinityOfThisThread();
    EXPECT_EQ(CPU_COUNT(&set), 1);
    EXPECT_TRUE(CPU_ISSET(cpu, &set));
    sched_yield();  // the next time it runs, it runs there
    EXPECT_EQ(sched_getcpu(), cpu);
  });
  t.join();
}

TEST(PinThisThread, MinusOneLeavesTheThreadFree) {
  std::thread t([] {
    const cpu_set_t before = affinityOfThisThread();
    EXPECT_EQ(pinThisThread(-1), "");
    const cpu_set_t after = affinityOfThisThread();
    EXPECT_TRUE(CPU_EQUAL(&before, &after));
  });
  t.join();
}

TEST(PinThisThread, ACpuTheProcessLacksIsRefusedNamedAndLeavesTheThreadFree) {
  const long online = sysconf(_SC_NPROCESSORS_CONF);
  const int missing = static_cast<int>(online) + 3;  // never a CPU of this machine
  std::thread t([missing] {
    const cpu_set_t before = affinityOfThisThread();
    const std::string why = pinThisThread(missing);
    EXPECT_NE(why.find("CPU " + std::to_string(missing)), std::string::npos) << why;
    const cpu_set_t after = affinityOfThisThread();
    EXPECT_TRUE(CPU_EQUAL(&before, &after));
    EXPECT_NE(pinThisThread(CPU_SETSIZE + 5), "");  // beyond any cpu_set_t: refused, not undefined
  });
  t.join();
}

TEST(EnterRealtime, NamesWhatWasRefusedAndDoesTheRest) {
  const long online = sysconf(_SC_NPROCESSORS_CONF);
  const int missing = static_cast<int>(online) + 3;
  std::thread t([missing] {
    EXPECT_EQ(enterRealtime(0, -1), "");  // nothing asked, nothing refused
    const std::string why = enterRealtime(0, missing);
    EXPECT_EQ(why.rfind("not pinned: CPU " + std::to_string(missing), 0), 0u) << why;
    const int cpu = firstAllowedCpu();
    EXPECT_EQ(enterRealtime(0, cpu), "");
    const cpu_set_t set = affinityOfThisThread();
    EXPECT_EQ(CPU_COUNT(&set), 1);
    EXPECT_TRUE(CPU_ISSET(cpu, &set));
  });
  t.join();
}

TEST(ThreadName, YokeAndRoleFromTheNodeName) {
  EXPECT_EQ(threadName("/pilot/controller", "ctrl"), "pilot/ctrl");
  EXPECT_EQ(threadName("/pair/copilot/hardware", "hw"), "copilot/hw");
  EXPECT_EQ(threadName("/coupling", "coupling"), "coupling");
}

std::int32_t readCpuDmaLatency() {
  std::FILE* f = std::fopen("/dev/cpu_dma_latency", "rb");
  if (!f) return -1;
  std::int32_t value = -1;
  const std::size_t n = std::fread(&value, sizeof(value), 1, f);
  std::fclose(f);
  return n == 1 ? value : -1;
}

TEST(CpuLatencyRequest, HeldWhileTheObjectLivesAndDroppedAfter) {
  const std::int32_t before = readCpuDmaLatency();
  if (before < 0) GTEST_SKIP() << "/dev/cpu_dma_latency cannot be read here (not root?): not tested";
  if (before == 0) GTEST_SKIP() << "another process holds /dev/cpu_dma_latency at 0: a request of 7 us cannot show";
  {
    CpuLatencyRequest request;
    const std::string why = request.request(7);
    if (!why.empty()) GTEST_SKIP() << why << ": not tested";
    // The kernel's value is the smallest open request: ours, unless a smaller one was already held.
    const std::int32_t held = readCpuDmaLatency();
    EXPECT_EQ(held, before < 7 ? before : 7);
  }
  EXPECT_EQ(readCpuDmaLatency(), before);
}

}  // namespace
}  // namespace active_yoke
