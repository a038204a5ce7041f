// The EDS reader and the check of a drive configuration against an EDS: the shipped EDS of the virtual drive
// agrees with the virtual drive's own object dictionary (an independent description of the same device), the
// shipped config/bench.yaml fits it, and each kind of mismatch is named with node, object and what is wrong.
#include <gtest/gtest.h>

#include "active_yoke/core/can/eds.h"
#include "active_yoke/core/can/virtual_drive.h"
#include "active_yoke/core/config/bench_config.h"
#include "active_yoke/core/config/yoke_config.h"

namespace active_yoke {
namespace can {
namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;
const std::string kEds = kRoot + "/config/eds/virtual_cia402_drive.eds";

bool anyContains(const std::vector<std::string>& v, const std::string& a, const std::string& b) {
  for (const auto& s : v)
    if (s.find(a) != std::string::npos && s.find(b) != std::string::npos) return true;
  return false;
}
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

TEST(Eds, TheVirtualDrivesEdsAgreesWithItsObjectDictionary) {
  const Eds eds = Eds::load(kEds);
  ASSERT_GE(eds.size(), 27u);
  VirtualCanDrive drive;
  for (std::uint16_t idx : {0x1400, 0x1800, 0x1801}) {  // what virtual_can_bench adds
    drive.od().addInteger(idx, 0, 1, OdAccess::kConst, idx == 0x1400 ? 5 : 2);
    drive.od().addInteger(idx, 2, 1, OdAccess::kReadWrite, 0xFF);
  }
  int checked = 0;
  for (std::uint32_t index = 0x1000; index <= 0x6FFF; ++index)
    for (unsigned sub = 0; sub < 8; ++sub) {
      const EdsEntry* e = eds.find(static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub));
      if (!e) continue;
      ++checked;
      SCOPED_TRACE(std::to_string(index) + ":" + std::to_string(sub) + " " + e->name);
      ASSERT_TRUE(drive.od().exists(static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub)));
      std::uint8_t buf[8];
      std::size_t n = 0;
      const std::uint32_t r = drive.od().read(static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub), buf,
                                              sizeof buf, n);
      EXPECT_EQ(r, 0u) << "every object of this EDS is readable";
      EXPECT_EQ(n, edsDataTypeSize(e->data_type));
      // Writable in the EDS <=> the dictionary takes a write of that size (written back with its own value).
      const bool eds_writable = e->access == "rw" || e->access == "wo" || e->access == "rww" || e->access == "rwr";
      EXPECT_EQ(drive.od().write(static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub), buf, n) == 0u,
                eds_writable);
    }
  EXPECT_EQ(checked, static_cast<int>(eds.size()));
}

TEST(Eds, TheShippedBenchConfigurationFitsTheVirtualDrivesEds) {
  const BenchConfig bench = loadBenchConfig(kRoot + "/config/bench.yaml");
  const YokeConfig yc = loadYokeConfig(kRoot + "/config/yoke.yaml");
  const BenchYokeConfig& y = bench.yoke("pilot", "bench.yaml");
  const auto writes = benchDriveStartupWrites(bench, y, yc);
  const auto problems = checkAgainstEds(Eds::load(kEds), y.drive.node_id, writes, y.drive.tpdos, y.drive.rpdos);
  EXPECT_TRUE(problems.empty()) << join(problems);
}

TEST(Eds, EachMismatchIsNamedWithNodeObjectAndWhatIsWrong) {
  const std::string text =
      "[6060]\nDataType=0x0002\nAccessType=rw\n"
      "[6072]\nDataType=0x0007\nAccessType=rw\n"      // UNSIGNED32: the write has 2 bytes
      "[1017]\nDataType=0x0006\nAccessType=ro\n"      // read-only: cannot be written
      "[6041]\nDataType=0x0006\nAccessType=wo\n"      // write-only: cannot be sent in a TPDO
      "[6040]\nDataType=0x0006\nAccessType=rw\n";
  const Eds eds = Eds::parse(text, "drive.eds");
  const std::vector<SdoWrite> writes{{0x6060, 0, 1, 10, "modes of operation"}, {0x6072, 0, 2, 781, "max torque"},
                                     {0x1017, 0, 2, 100, "producer heartbeat time"},
                                     {0x6007, 0, 2, 3, "abort connection option"}};
  const std::vector<PdoConfig> tpdos{{"tpdo1", 0x181, {{"statusword", "uint16", 0, 1}}}};
  const std::vector<PdoConfig> rpdos{{"rpdo1", 0x201, {{"controlword", "uint16", 0, 1}, {"target_torque", "int16", 2, 1}}}};
  const auto p = checkAgainstEds(eds, 1, writes, tpdos, rpdos);
  EXPECT_EQ(p.size(), 5u) << join(p);
  EXPECT_TRUE(anyContains(p, "node 1 0x6072:00 (max torque)", "2 bytes configured, but DataType 0x0007 has 4 bytes")) << join(p);
  EXPECT_TRUE(anyContains(p, "node 1 0x1017:00", "AccessType ro in drive.eds, but it is written")) << join(p);
  EXPECT_TRUE(anyContains(p, "node 1 0x6007:00 (abort connection option)", "not in drive.eds")) << join(p);
  EXPECT_TRUE(anyContains(p, "node 1 0x6041:00 (statusword in tpdo1)", "AccessType wo in drive.eds, but it is read")) << join(p);
  EXPECT_TRUE(anyContains(p, "node 1 0x6071:00 (target_torque in rpdo1)", "not in drive.eds")) << join(p);
}

TEST(Eds, ParseErrorsNameTheSourceTheLineAndTheValue) {
  try {
    Eds::parse("[6060]\nDataType=seven\n", "x.eds");
    FAIL() << "accepted DataType = seven";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("x.eds line 2: DataType = 'seven'"), std::string::npos) << e.what();
  }
  try {
    Eds::parse("[6060]\nDataType=0x0002\nAccessType=readwrite\n", "x.eds");
    FAIL() << "accepted AccessType = readwrite";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 3: AccessType = 'readwrite': allowed ro, wo, rw, rwr, rww, const"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(Eds::parse("[6060\n", "x.eds"), std::invalid_argument);
  EXPECT_THROW(Eds::load("/nonexistent/drive.eds"), std::runtime_error);
  // Sub-indices are read from [XXXXsubY], comments and non-object sections are skipped.
  const Eds eds = Eds::parse("; c\n[FileInfo]\nFileName=a.eds\n[1016]\nSubNumber=2\n[1016sub1]\nDataType=0x0007\nAccessType=rw\n", "a");
  ASSERT_NE(eds.find(0x1016, 1), nullptr);
  EXPECT_EQ(eds.find(0x1016, 1)->data_type, 0x0007);
  EXPECT_EQ(eds.find(0x1016, 0), nullptr);
  EXPECT_EQ(eds.size(), 1u);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
