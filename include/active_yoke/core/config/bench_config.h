// config/bench.yaml: the CAN side of the bench, per yoke: interface, bitrate, node IDs, PDO mappings, scalings,
// heartbeat times, the receive deadline inside the cycle, the start-up SDO writes and the SDO timeout. Every
// error names the key, the value and what is allowed (ConfigError), as config/yoke.yaml's do.
// The drive's own limits (0x6072 / 0x6073), 0x6007 and 0x1016 are not written here: they follow from
// config/yoke.yaml (benchStartupWrites()), so the drive enforces the same clamp as the node.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "active_yoke/core/can/cia401.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/identity.h"
#include "active_yoke/core/can/pdo_mapping.h"
#include "active_yoke/core/can/sdo_sequence.h"
#include "active_yoke/core/config/config_error.h"

namespace YAML {
class Node;
}

namespace active_yoke {

struct YokeConfig;

struct BenchDriveConfig {
  std::uint8_t node_id = 1;
  std::uint16_t heartbeat_ms = 100;                  // the drive's producer time 0x1017 [ms]
  double heartbeat_timeout = 0.0;                    // master's consumer time of the drive [s]; 0: 3 periods
  std::uint16_t master_heartbeat_consumer_ms = 300;  // the drive's 0x1016 consumer time of the master [ms]
  can::DriveScaling scaling;                         // rated torque/current, counts per rev (gear from yoke.yaml)
  std::vector<can::PdoConfig> tpdos;                 // keys: statusword, torque_actual, position_actual,
                                                     // velocity_actual, current_actual, mode_display
  std::vector<can::PdoConfig> rpdos;                 // keys: controlword, target_torque
  std::vector<can::SdoWrite> startup_sdo;            // extra writes of this drive model, before the safety ones
  std::string eds_file;                              // the drive's EDS; "" = no check (package-relative or absolute)
  can::DeviceIdentity identity;                      // 0x1018 expected (`identity`; unset subs: the EDS's, else none)
};

struct BenchSensorConfig {
  std::uint8_t node_id = 0x11;
  std::uint16_t heartbeat_ms = 100;   // the module's producer time 0x1017 [ms]
  double heartbeat_timeout = 0.0;     // master's consumer time [s]; 0: 3 periods
  std::vector<can::PdoConfig> tpdos;  // keys: torque_sensor, potentiometer (raw counts, scale 1)
  can::AnalogInputConfig torque;      // 0x6401 channel of the torque sensor, [N.m]
  can::AnalogInputConfig potentiometer;  // 0x6401 channel of the potentiometer, [rad]
  std::vector<can::SdoWrite> startup_sdo;
  can::DeviceIdentity identity;       // 0x1018 expected (`identity`; unset subs are not checked)
};

struct BenchYokeConfig {
  std::string yoke;
  std::string can_interface = "can0";
  double bitrate = 1e6;             // [bit/s]
  double receive_deadline = 6e-4;   // TPDOs of a SYNC are collected until this long after it [s]
  double sdo_timeout = 0.1;         // per SDO response [s]
  double boot_timeout = 5.0;        // wait for the nodes' boot-up / heartbeat at start-up [s]
  BenchDriveConfig drive;
  BenchSensorConfig sensor;
};

struct BenchConfig {
  std::uint8_t master_node_id = 0x7F;
  std::uint16_t master_heartbeat_ms = 50;  // the master's own producer time [ms]
  std::map<std::string, BenchYokeConfig> yokes;
  // Throws ConfigError naming `yokes` and the names present.
  const BenchYokeConfig& yoke(const std::string& name, const std::string& source) const;
};

BenchConfig parseBenchConfig(const YAML::Node& node, const std::string& source);
BenchConfig loadBenchConfig(const std::string& path);
BenchConfig parseBenchConfigText(const std::string& yaml_text, const std::string& source);

// The drive's start-up writes: the drive model's own list from bench.yaml, then modes of operation 0x6060 = 10,
// 0x6007 = quick stop, 0x1016:1 = the master's heartbeat, 0x1017, and 0x6072 / 0x6073 from yoke.yaml's
// safety.hard_torque_clamp and safety.peak_current. Throws ConfigError when a limit does not fit the drive's
// per mille range (naming the yoke.yaml key and the value).
std::vector<can::SdoWrite> benchDriveStartupWrites(const BenchConfig& bench, const BenchYokeConfig& yoke,
                                                   const YokeConfig& yoke_config);

}  // namespace active_yoke
