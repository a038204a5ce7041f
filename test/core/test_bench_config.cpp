// config/bench.yaml: the shipped file loads with the values the docs state; each kind of error (duplicate
// COB-ID, mapping over 8 bytes, unknown type, out-of-range value, ...) names the key, the value and what is
// allowed; the drive's start-up writes carry config/yoke.yaml's clamp.
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "active_yoke/core/config/bench_config.h"
#include "active_yoke/core/config/yoke_config.h"

namespace ay = active_yoke;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

std::string benchText() {
  std::ifstream in(kRoot + "/config/bench.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The shipped file with the first occurrence of `from` replaced by `to` (must exist).
std::string edited(const std::string& from, const std::string& to) {
  std::string t = benchText();
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

std::string errorOf(const std::string& text) {
  try {
    ay::parseBenchConfigText(text, "b.yaml");
  } catch (const ay::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

TEST(BenchConfig, ShippedFileLoads) {
  const ay::BenchConfig b = ay::loadBenchConfig(kRoot + "/config/bench.yaml");
  ASSERT_EQ(b.yokes.size(), 2u);
  const auto& p = b.yoke("pilot", "x");
  const auto& c = b.yoke("copilot", "x");
  EXPECT_EQ(p.can_interface, "can0");
  EXPECT_EQ(c.can_interface, "can1");
  EXPECT_EQ(p.bitrate, 1e6);
  EXPECT_EQ(p.drive.node_id, 1);
  EXPECT_EQ(p.sensor.node_id, 17);
  ASSERT_EQ(p.drive.tpdos.size(), 2u);
  EXPECT_EQ(p.drive.tpdos[0].cob_id, 0x181u);
  EXPECT_EQ(p.drive.rpdos[0].cob_id, 0x201u);
  EXPECT_EQ(p.sensor.tpdos[0].cob_id, 0x191u);
  EXPECT_EQ(p.drive.startup_sdo.size(), 3u);
  EXPECT_EQ(p.drive.startup_sdo[0].index, 0x1800);
  EXPECT_DOUBLE_EQ(p.sensor.potentiometer.gain, 0.0000625);
  EXPECT_EQ(b.master_node_id, 127);
  EXPECT_EQ(c.drive.tpdos[1].cob_id, 0x281u);  // the alias gives the copilot the same mapping on its own bus
}

TEST(BenchConfig, StartupWritesCarryTheYokeClamp) {
  const ay::BenchConfig b = ay::loadBenchConfig(kRoot + "/config/bench.yaml");
  const ay::YokeConfig y = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const auto w = ay::benchDriveStartupWrites(b, b.yoke("pilot", "x"), y);
  auto find = [&](std::uint16_t index) -> const ay::can::SdoWrite* {
    for (const auto& x : w)
      if (x.index == index) return &x;
    return nullptr;
  };
  ASSERT_NE(find(0x6072), nullptr);
  // 25 N.m at the yoke = 0.25 N.m at the motor = 781.25 per mille of 0.32 N.m, rounded down.
  EXPECT_EQ(find(0x6072)->value, 781u);
  // 25 N.m / (100 * 0.1 N.m/A) = 2.5 A = 833.3 per mille of 3 A, rounded down.
  EXPECT_EQ(find(0x6073)->value, 833u);
  EXPECT_EQ(find(0x6007)->value, 3u);                         // quick stop
  EXPECT_EQ(find(0x1016)->value, (127u << 16) | 300u);        // consumer of the master, 300 ms
  EXPECT_EQ(find(0x6060)->value, 10u);                        // cyclic synchronous torque
  EXPECT_EQ(w.front().index, 0x1800);                         // the drive model's own writes first
  ay::YokeConfig big = y;
  big.safety.hard_torque_clamp = 1e6;
  try {
    ay::benchDriveStartupWrites(b, b.yoke("pilot", "x"), big);
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ay::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("safety.hard_torque_clamp"), std::string::npos) << e.what();
  }
}

TEST(BenchConfig, DuplicateCobIdIsNamed) {
  const std::string e = errorOf(edited("- cob_id: 0x281", "- cob_id: 0x191"));
  EXPECT_NE(e.find("0x191"), std::string::npos) << e;
  EXPECT_NE(e.find("already used"), std::string::npos) << e;
  EXPECT_NE(e.find("yokes.pilot"), std::string::npos) << e;
}

TEST(BenchConfig, MappingOverEightBytesIsNamed) {
  const std::string e = errorOf(edited("{key: mode_display,    type: int8,   byte_offset: 6}",
                                       "{key: mode_display,    type: int16,  byte_offset: 7}"));
  EXPECT_NE(e.find("yokes.pilot.drive.tpdos[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("mode_display"), std::string::npos) << e;
  EXPECT_NE(e.find("8 data bytes"), std::string::npos) << e;
}

TEST(BenchConfig, UnknownTypeIsNamedWithTheAllowedOnes) {
  const std::string e = errorOf(edited("type: int32,  byte_offset: 4}", "type: float32, byte_offset: 4}"));
  EXPECT_NE(e.find("yokes.pilot.drive.tpdos[0].fields[2].type = float32"), std::string::npos) << e;
  EXPECT_NE(e.find("int8, uint8, int16, uint16, int32, uint32"), std::string::npos) << e;
}

TEST(BenchConfig, OutOfRangeValuesAreNamed) {
  std::string e = errorOf(edited("node_id: 1\n", "node_id: 200\n"));
  EXPECT_NE(e.find("yokes.pilot.drive.node_id = 200: must be an integer in [1, 127]"), std::string::npos) << e;
  e = errorOf(edited("bitrate: 1000000", "bitrate: 2000000"));
  EXPECT_NE(e.find("yokes.pilot.bitrate = 2000000"), std::string::npos) << e;
  e = errorOf(edited("receive_deadline: 0.0006", "receive_deadline: -1"));
  EXPECT_NE(e.find("yokes.pilot.receive_deadline = -1"), std::string::npos) << e;
  e = errorOf(edited("- cob_id: 0x181", "- cob_id: 0x900"));
  EXPECT_NE(e.find("yokes.pilot.drive.tpdos[0].cob_id = 0x900"), std::string::npos) << e;
  e = errorOf(edited("- cob_id: 0x181", "- cob_id: 0x601"));  // on the SDO service
  EXPECT_NE(e.find("reserved"), std::string::npos) << e;
}

TEST(BenchConfig, StartupSdoEntriesAreChecked) {
  std::string e = errorOf(edited("size: 1, value: 1, what: \"TPDO1", "size: 3, value: 1, what: \"TPDO1"));
  EXPECT_NE(e.find("yokes.pilot.drive.startup_sdo[0].size = 3"), std::string::npos) << e;
  e = errorOf(edited("size: 1, value: 1, what: \"TPDO1", "size: 1, value: 300, what: \"TPDO1"));
  EXPECT_NE(e.find("yokes.pilot.drive.startup_sdo[0].value = 300"), std::string::npos) << e;
}

TEST(BenchConfig, MissingAndUnknownKeys) {
  std::string e = errorOf(edited("{key: current_actual,", "{key: current_actua1,"));
  EXPECT_NE(e.find("current_actual"), std::string::npos) << e;
  e = errorOf(edited("bitrate: 1000000", "bitrat: 1000000"));
  EXPECT_NE(e.find("unknown key 'yokes.pilot.bitrat'"), std::string::npos) << e;
  e = errorOf(edited("can_interface: can1", "can_interface: can0"));
  EXPECT_NE(e.find("already used"), std::string::npos) << e;
  e = errorOf(edited("node_id: 17", "node_id: 1"));
  EXPECT_NE(e.find("yokes.pilot.sensor.node_id = 1"), std::string::npos) << e;
}

TEST(BenchConfig, UnknownYokeListsTheNames) {
  const ay::BenchConfig b = ay::loadBenchConfig(kRoot + "/config/bench.yaml");
  try {
    b.yoke("navigator", "b.yaml");
    ADD_FAILURE();
  } catch (const ay::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("copilot, pilot"), std::string::npos) << e.what();
  }
}

}  // namespace
