// One cycle's CAN work on the master side (issue 10, budget <= 20 us CPU per cycle): send SYNC, decode the
// TPDOs of that SYNC (drive TPDO1 8 B, TPDO2 7 B, sensor TPDO1 4 B), run the CiA 402 supervisor and the unit
// conversions, encode and send the RPDO.
//   BM_CanCycleLogic/1, /2      the protocol work for one and two yokes, frames into a null sink
//   BM_CanCycleSocketpair       the same for one yoke through a real AF_UNIX SOCK_SEQPACKET socketpair,
//                               system calls included, and the simulated drive's side in the same thread
//                               (receive SYNC, send 3 TPDOs, receive the RPDO): an upper bound of the master's cost
#include <sys/socket.h>
#include <time.h>

#include <cstdio>
#include <string>

#include <vector>

#include <benchmark/benchmark.h>

#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/cia401.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/sync_cycle.h"

namespace can = active_yoke::can;

namespace {

class NullSink : public can::FrameSink {
 public:
  bool send(const can::CanFrame& f) override {
    benchmark::DoNotOptimize(f);
    ++frames;
    return true;
  }
  long frames = 0;
};

struct Yoke {
  can::SyncCycle cycle;
  can::Cia402Supervisor supervisor;
  can::DriveUnits units;
  can::AnalogInput torque_sensor;
  can::AnalogInput potentiometer;
  can::CanFrame tpdos[3];
};

can::SyncCycle makeCycle(unsigned node) {
  std::vector<can::PdoConfig> t = {
      {"drive_tpdo1", 0x180 + node, {{"statusword", "uint16", 0, 1}, {"torque_actual", "int16", 2, 1}, {"position_actual", "int32", 4, 1}}},
      {"drive_tpdo2", 0x280 + node, {{"velocity_actual", "int32", 0, 1}, {"current_actual", "int16", 4, 1}, {"mode_display", "int8", 6, 1}}},
      {"sensor_tpdo1", 0x190 + node, {{"torque_sensor", "int16", 0, 1}, {"potentiometer", "int16", 2, 1}}}};
  std::vector<can::PdoConfig> r = {
      {"drive_rpdo1", 0x200 + node, {{"controlword", "uint16", 0, 1}, {"target_torque", "int16", 2, 1}}}};
  return can::SyncCycle(can::compilePdoSet(t), can::compilePdoSet(r));
}

Yoke makeYoke(unsigned node) {
  can::DriveScaling ds;
  ds.rated_torque = 0.32;
  ds.rated_current = 3.0;
  ds.counts_per_rev = 10000;
  ds.gear_ratio = 100;
  can::AnalogInputConfig ts{"torque_sensor", 1, 0.002, 0.0, -40.0, 40.0};
  can::AnalogInputConfig pot{"potentiometer", 2, 1e-4, 0.0, -1.7, 1.7};
  Yoke y{makeCycle(node), can::Cia402Supervisor(), can::DriveUnits(ds), can::AnalogInput(ts), can::AnalogInput(pot), {}};
  char id[3][16];
  std::snprintf(id[0], sizeof id[0], "%03X", 0x180 + node);
  std::snprintf(id[1], sizeof id[1], "%03X", 0x280 + node);
  std::snprintf(id[2], sizeof id[2], "%03X", 0x190 + node);
  y.tpdos[0] = can::candumpFrame(std::string(id[0]) + "#37060CFE90D00300");
  y.tpdos[1] = can::candumpFrame(std::string(id[1]) + "#102700002C010A");
  y.tpdos[2] = can::candumpFrame(std::string(id[2]) + "#8813A03D");
  y.supervisor.requestEnable();
  return y;
}

// What the hardware node does with the decoded values and the command, per yoke.
double useAndCommand(Yoke& y, can::FrameSink& sink, double torque_command) {
  const double* d1 = y.cycle.values(0);
  const double* d2 = y.cycle.values(1);
  const double* s1 = y.cycle.values(2);
  const std::uint16_t cw = y.supervisor.update(static_cast<std::uint16_t>(d1[0]), static_cast<std::int8_t>(d2[2]));
  double state = y.units.torqueFromDrive(static_cast<std::int16_t>(d1[1]));
  state += y.units.positionFromDrive(static_cast<std::int32_t>(d1[2]));
  state += y.units.velocityFromDrive(static_cast<std::int32_t>(d2[0]));
  state += y.units.currentFromDrive(static_cast<std::int16_t>(d2[1]));
  state += y.torque_sensor.convert(static_cast<std::int16_t>(s1[0])).value;
  state += y.potentiometer.convert(static_cast<std::int16_t>(s1[1])).value;
  const double cmd[2] = {static_cast<double>(cw),
                         static_cast<double>(y.supervisor.torqueActive() ? y.units.targetTorque(torque_command) : 0)};
  y.cycle.sendRpdo(0, cmd, 2, sink);
  return state;
}

void BM_CanCycleLogic(benchmark::State& state) {
  const int yokes = static_cast<int>(state.range(0));
  std::vector<Yoke> y;
  y.reserve(2);
  for (int i = 0; i < yokes; ++i) y.push_back(makeYoke(1 + i));
  NullSink sink;
  double torque = 0.0;
  for (auto _ : state) {
    for (Yoke& k : y) {
      k.cycle.beginCycle(sink);
      for (const can::CanFrame& f : k.tpdos) k.cycle.onFrame(f);
      k.cycle.endReceive();
      benchmark::DoNotOptimize(useAndCommand(k, sink, torque));
    }
    torque += 1e-3;
    if (torque > 20.0) torque = -20.0;
  }
  state.counters["frames/cycle"] = benchmark::Counter(static_cast<double>(sink.frames) / state.iterations());
}
BENCHMARK(BM_CanCycleLogic)->Arg(1)->Arg(2);

void BM_CanCycleSocketpair(benchmark::State& state) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv) != 0) {
    state.SkipWithError("socketpair failed");
    return;
  }
  can::CanTransport master = can::CanTransport::adopt(sv[0], "master");
  can::CanTransport drive = can::CanTransport::adopt(sv[1], "drive");
  Yoke y = makeYoke(1);
  double torque = 0.0;
  long missing = 0;
  for (auto _ : state) {
    y.cycle.beginCycle(master);
    can::CanFrame f;
    drive.receive(f);
    for (const can::CanFrame& t : y.tpdos) drive.send(t);
    std::int64_t ts;
    while (master.receive(f, &ts) == can::ReceiveResult::kFrame) y.cycle.onFrame(f);
    if (!y.cycle.allArrived()) ++missing;
    y.cycle.endReceive();
    benchmark::DoNotOptimize(useAndCommand(y, master, torque));
    drive.receive(f);
    torque += 1e-3;
    if (torque > 20.0) torque = -20.0;
  }
  state.counters["missing"] = static_cast<double>(missing);
}
BENCHMARK(BM_CanCycleSocketpair);

double threadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// As BM_CanCycleSocketpair, but only the master's part is timed (thread CPU time around it): send SYNC,
// read the TPDOs until the queue is empty, supervisor and conversions, send the RPDO.
void BM_CanCycleSocketpairMasterOnly(benchmark::State& state) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv) != 0) {
    state.SkipWithError("socketpair failed");
    return;
  }
  can::CanTransport master = can::CanTransport::adopt(sv[0], "master");
  can::CanTransport drive = can::CanTransport::adopt(sv[1], "drive");
  Yoke y = makeYoke(1);
  double torque = 0.0;
  for (auto _ : state) {
    const double t0 = threadCpuSeconds();
    y.cycle.beginCycle(master);
    const double t1 = threadCpuSeconds();
    can::CanFrame f;
    drive.receive(f);
    for (const can::CanFrame& t : y.tpdos) drive.send(t);
    const double t2 = threadCpuSeconds();
    std::int64_t ts;
    while (master.receive(f, &ts) == can::ReceiveResult::kFrame) y.cycle.onFrame(f);
    y.cycle.endReceive();
    benchmark::DoNotOptimize(useAndCommand(y, master, torque));
    const double t3 = threadCpuSeconds();
    drive.receive(f);
    state.SetIterationTime((t1 - t0) + (t3 - t2));
    torque += 1e-3;
    if (torque > 20.0) torque = -20.0;
  }
}
BENCHMARK(BM_CanCycleSocketpairMasterOnly)->UseManualTime();

}  // namespace

BENCHMARK_MAIN();
