// config/flightgear/c172p.yaml: the shipped file loads, its properties are all in the shipped protocol file (a
// decoder is built from both), relative protocol names resolve to the package's flightgear/Protocol, and an
// unknown key or a value out of range stops the load naming it.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "active_yoke/core/config/config_error.h"
#include "active_yoke/core/config/flightgear_config.h"

namespace ay = active_yoke;
namespace fg = active_yoke::flightgear;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;
const std::string kProtocolDir = kRoot + "/flightgear/Protocol";

std::string shippedText() {
  std::ifstream in(kRoot + "/config/flightgear/c172p.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string errorOf(const std::string& from, const std::string& to) {
  std::string t = shippedText();
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  t.replace(at, from.size(), to);
  try {
    ay::parseFlightGearConfigText(t, "c.yaml", kProtocolDir);
  } catch (const ay::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FlightGearConfig, ShippedC172pLoadsAndMatchesTheShippedProtocol) {
  const ay::FlightGearConfig c = ay::loadFlightGearConfig(kRoot + "/config/flightgear/c172p.yaml", kProtocolDir);
  EXPECT_EQ(c.bridge.output_protocol, kProtocolDir + "/active_yoke-out.xml");
  EXPECT_EQ(c.bridge.autopilot_protocol, kProtocolDir + "/active_yoke-in-ap.xml");
  EXPECT_EQ(c.bridge.properties.ap_pitch_engaged, "/autopilot/KAP140/locks/pitch-axis");
  EXPECT_EQ(c.bridge.listen_port, 5701);
  EXPECT_DOUBLE_EQ(c.bridge.link.axis.travel, 0.35);
  EXPECT_DOUBLE_EQ(c.send_rate, 30.0);
  // Every property it names is a chunk of the protocol file (the decoder throws otherwise).
  EXPECT_NO_THROW(fg::FlightStateDecoder(
      fg::loadGenericProtocol(c.bridge.output_protocol, fg::Direction::kOutput), c.bridge.properties));
}

TEST(FlightGearConfig, BadValuesAreRefusedNamingKeyValueAndRange) {
  EXPECT_NE(errorOf("stale_time: 1.0", "stale_time: 0.0").find("flightgear.link.stale_time = 0"), std::string::npos);
  EXPECT_NE(errorOf("listen_port: 5701", "listen_port: 70000").find("listen_port = 70000"), std::string::npos);
  EXPECT_NE(errorOf("travel: 0.35", "travel: 3").find("flightgear.axis.travel = 3"), std::string::npos);
  EXPECT_NE(errorOf("pull_sign: 1", "pull_sign: 0").find("pull_sign"), std::string::npos);
  EXPECT_NE(errorOf("publish: 50.0", "publish: 5000").find("flightgear.rates.publish = 5000"), std::string::npos);
  EXPECT_NE(errorOf("  axis:", "  axes:").find("axes"), std::string::npos);  // an unknown key
  EXPECT_NE(errorOf("    airspeed_kt: /velocities/airspeed-kt", "    airspeed_kt: ''").find("airspeed_kt"),
            std::string::npos);
}
