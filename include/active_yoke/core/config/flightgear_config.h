// The schema of config/flightgear/<aircraft>.yaml: the bridge's protocol files, property mapping, network,
// link and axis settings, read through the checking loader (unknown keys and values out of range are refused
// naming the key, the value and the allowed range). Its own library (active_yoke_flightgear_config), so that the
// loop's configuration does not link tinyxml2.
#pragma once

#include <string>

#include "active_yoke/core/flightgear/flightgear_bridge.h"

namespace active_yoke {

struct FlightGearConfig {
  flightgear::FlightGearBridgeConfig bridge;  // protocol paths resolved
  double publish_rate = 50.0;  // [Hz]
  double send_rate = 30.0;     // [Hz]
};

// `protocol_dir`: where relative protocol file names are found (the package's flightgear/Protocol).
// Throws ConfigError.
FlightGearConfig loadFlightGearConfig(const std::string& path, const std::string& protocol_dir);
FlightGearConfig parseFlightGearConfigText(const std::string& yaml_text, const std::string& source,
                                           const std::string& protocol_dir);

}  // namespace active_yoke
