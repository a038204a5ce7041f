// PDO packing and unpacking against frames computed by hand (little-endian two's complement), saturation,
// NaN refusal, and the start-up validation messages (they must name the PDO, the key, the value and what is
// allowed).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/pdo_mapping.h"

namespace active_yoke {
namespace can {
namespace {

PdoConfig driveTpdo1() {
  return PdoConfig{"drive_tpdo1", 0x181,
                   {{"statusword", "uint16", 0, 1.0}, {"torque_actual", "int16", 2, 0.001},
                    {"position_actual", "int32", 4, 1.0}}};
}

PdoConfig driveRpdo1() {
  return PdoConfig{"drive_rpdo1", 0x201, {{"controlword", "uint16", 0, 1.0}, {"target_torque", "int16", 2, 1.0}}};
}

std::string errorOf(const PdoConfig& c) {
  try {
    PdoCodec codec(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PdoMapping, DecodesAHandComputedDriveTpdo) {
  const PdoCodec codec(driveTpdo1());
  EXPECT_EQ(codec.length(), 8);
  EXPECT_EQ(codec.fieldCount(), 3u);
  EXPECT_EQ(codec.fieldIndex("position_actual"), 2);
  EXPECT_EQ(codec.fieldIndex("nope"), -1);
  // statusword 0x0627, torque -500 per mille = 0xFE0C, position 250000 = 0x0003D090.
  const CanFrame f = candumpFrame("181#27060CFE90D00300");
  double v[3] = {0, 0, 0};
  ASSERT_TRUE(codec.decode(f, v, 3));
  EXPECT_EQ(v[0], 0x0627);
  EXPECT_DOUBLE_EQ(v[1], -0.5);
  EXPECT_EQ(v[2], 250000.0);
  EXPECT_EQ(codec.raw(f, 1), -500);
}

TEST(PdoMapping, SignExtensionAtTheExtremes) {
  const PdoCodec codec(PdoConfig{"x", 0x281,
                                 {{"a", "int8", 0, 1.0}, {"b", "uint8", 1, 1.0}, {"c", "int16", 2, 1.0},
                                  {"d", "int32", 4, 1.0}}});
  const CanFrame f = candumpFrame("281#80FF0080FFFFFFFF");
  double v[4];
  ASSERT_TRUE(codec.decode(f, v, 4));
  EXPECT_EQ(v[0], -128.0);
  EXPECT_EQ(v[1], 255.0);
  EXPECT_EQ(v[2], -32768.0);
  EXPECT_EQ(v[3], -1.0);
  const PdoCodec u(PdoConfig{"u", 0x282, {{"big", "uint32", 0, 1.0}}});
  ASSERT_TRUE(u.decode(candumpFrame("282#FFFFFFFF"), v, 1));
  EXPECT_EQ(v[0], 4294967295.0);
  // Issue 18: a PDO longer than its mapping is refused (another mapping, or a spoofed frame).
  EXPECT_FALSE(u.decode(candumpFrame("282#0000000001"), v, 1));
  EXPECT_EQ(v[0], 4294967295.0);
}

TEST(PdoMapping, RefusesOtherFramesAndShortOnes) {
  const PdoCodec codec(driveTpdo1());
  double v[3] = {7, 7, 7};
  EXPECT_FALSE(codec.decode(candumpFrame("182#27060CFE90D00300"), v, 3));  // another COB-ID
  EXPECT_FALSE(codec.decode(candumpFrame("181#27060CFE90D003"), v, 3));    // 7 bytes: malformed
  EXPECT_FALSE(codec.decode(candumpFrame("181#R8"), v, 3));                // remote
  EXPECT_EQ(v[0], 7.0);
  EXPECT_TRUE(codec.decode(candumpFrame("181#27060CFE90D00300"), v, 1));  // only the first value wanted
  EXPECT_EQ(v[0], 0x0627);
  EXPECT_EQ(v[1], 7.0);
}

TEST(PdoMapping, EncodesAHandComputedRpdo) {
  const PdoCodec codec(driveRpdo1());
  const double v[2] = {0x000F, 625};
  CanFrame f;
  std::uint32_t sat = 99;
  ASSERT_TRUE(codec.encode(v, 2, f, &sat));
  EXPECT_EQ(toCandump(f), "201#0F007102");
  EXPECT_EQ(sat, 0u);
  const double neg[2] = {0x0006, -625};
  ASSERT_TRUE(codec.encode(neg, 2, f));
  EXPECT_EQ(toCandump(f), "201#06008FFD");
}

TEST(PdoMapping, ScalesRoundsAndSaturates) {
  const PdoCodec codec(PdoConfig{"s", 0x301, {{"torque", "int16", 0, 0.0005}, {"u", "uint8", 2, 1.0}}});
  CanFrame f;
  std::uint32_t sat = 0;
  double v[2] = {0.3125, 2.6};  // 625 counts, 3
  ASSERT_TRUE(codec.encode(v, 2, f, &sat));
  EXPECT_EQ(toCandump(f), "301#710203");
  v[0] = 100.0;  // 200000 counts > 32767
  v[1] = -4.0;   // below 0
  ASSERT_TRUE(codec.encode(v, 2, f, &sat));
  EXPECT_EQ(toCandump(f), "301#FF7F00");
  EXPECT_EQ(sat, 3u);
  v[0] = -100.0;
  v[1] = 300.0;
  ASSERT_TRUE(codec.encode(v, 2, f, &sat));
  EXPECT_EQ(toCandump(f), "301#0080FF");
  // Round trip through the scale.
  double back[2];
  ASSERT_TRUE(codec.decode(f, back, 2));
  EXPECT_DOUBLE_EQ(back[0], -32768 * 0.0005);
}

TEST(PdoMapping, NonFiniteValuesAreRefused) {
  const PdoCodec codec(driveRpdo1());
  CanFrame f;
  const double v[2] = {0x000F, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_FALSE(codec.encode(v, 2, f));
  EXPECT_EQ(toCandump(f), "201#0F000000");  // packed as zero torque
  const double inf[2] = {std::numeric_limits<double>::infinity(), 0};
  EXPECT_FALSE(codec.encode(inf, 2, f));
  EXPECT_FALSE(codec.encode(v, 1, f));  // too few values
}

TEST(PdoMapping, ValidationNamesKeyValueAndAllowed) {
  PdoConfig c = driveTpdo1();
  c.fields[2].type = "float32";
  std::string e = errorOf(c);
  EXPECT_NE(e.find("pdo 'drive_tpdo1' field 'position_actual' type = 'float32': unknown; allowed: int8, uint8, "
                   "int16, uint16, int32, uint32"),
            std::string::npos)
      << e;

  c = driveTpdo1();
  c.fields[2].byte_offset = 6;
  e = errorOf(c);
  EXPECT_NE(e.find("field 'position_actual' byte_offset = 6 with int32 (4 bytes) ends at byte 10"), std::string::npos)
      << e;

  c = driveTpdo1();
  c.fields[1].byte_offset = 1;
  e = errorOf(c);
  EXPECT_NE(e.find("field 'torque_actual' byte_offset = 1 (int16) overlaps"), std::string::npos) << e;

  c = driveTpdo1();
  c.fields[1].key = "statusword";
  EXPECT_NE(errorOf(c).find("appears twice"), std::string::npos);

  c = driveTpdo1();
  c.fields[0].scale = 0.0;
  EXPECT_NE(errorOf(c).find("field 'statusword' scale = 0"), std::string::npos);
  c.fields[0].scale = std::nan("");
  EXPECT_NE(errorOf(c).find("must be finite"), std::string::npos);

  c = driveTpdo1();
  c.cob_id = 0x800;
  EXPECT_NE(errorOf(c).find("cob_id = 0x800: allowed 0x001..0x7FF"), std::string::npos) << errorOf(c);
  c.cob_id = 0x581;
  EXPECT_NE(errorOf(c).find("reserved"), std::string::npos);
  c.cob_id = 0x080;
  EXPECT_NE(errorOf(c).find("reserved"), std::string::npos);

  c = driveTpdo1();
  c.fields.clear();
  EXPECT_NE(errorOf(c).find("has 0 fields: allowed 1..8"), std::string::npos);
}

TEST(PdoMapping, SetRejectsDuplicateCobIds) {
  PdoConfig a = driveTpdo1();
  PdoConfig b = driveRpdo1();
  EXPECT_EQ(compilePdoSet({a, b}).size(), 2u);
  b.cob_id = 0x181;
  try {
    compilePdoSet({a, b});
    FAIL() << "duplicate accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pdo 'drive_rpdo1' cob_id = 0x181: already used by pdo 'drive_tpdo1'"),
              std::string::npos)
        << e.what();
  }
  b = driveRpdo1();
  b.name = "drive_tpdo1";
  EXPECT_THROW(compilePdoSet({a, b}), std::invalid_argument);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
