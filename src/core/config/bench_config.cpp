// The schema of config/bench.yaml. PDO mappings and SDO write lists are checked by the CAN layer's own
// validators (PdoCodec, compilePdoSet, validateSdoWrites), whose messages already name the PDO, the field, the
// value and what is allowed; here each is named by its key path in the file.
#include "active_yoke/core/config/bench_config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "active_yoke/core/config/yoke_config.h"
#include "config_reader.h"

namespace active_yoke {

using config_detail::anyNumber;
using config_detail::closed;
using config_detail::loadYamlFile;
using config_detail::nonNegative;
using config_detail::positive;
using config_detail::Section;

namespace {

std::vector<can::PdoConfig> readPdos(const Section& s, const std::string& key) {
  std::vector<can::PdoConfig> out;
  for (const Section& p : s.list(key, {"cob_id", "fields"})) {
    can::PdoConfig c;
    c.name = p.path();
    p.requireKey("cob_id", "the PDO's 11-bit COB-ID, e.g. 0x181");
    c.cob_id = static_cast<std::uint32_t>(p.integer("cob_id", 0x001, 0x7FF, "11-bit COB-ID", 0));
    for (const Section& f : p.list("fields", {"key", "type", "byte_offset", "scale"})) {
      can::PdoFieldConfig fc;
      fc.key = f.requiredString("key");
      fc.type = f.requiredChoice("type", {"int8", "uint8", "int16", "uint16", "int32", "uint32"});
      fc.byte_offset = static_cast<unsigned>(f.integer("byte_offset", 0, 7, "byte", 0));
      fc.scale = f.number("scale", anyNumber(), "SI unit per count", 1.0);
      c.fields.push_back(fc);
    }
    try {
      can::PdoCodec check(c);
    } catch (const std::invalid_argument& e) {
      p.fail(e.what());
    }
    out.push_back(c);
  }
  return out;
}

std::vector<can::SdoWrite> readSdoWrites(const Section& s) {
  std::vector<can::SdoWrite> out;
  for (const Section& w : s.list("startup_sdo", {"index", "subindex", "size", "value", "what"})) {
    can::SdoWrite c;
    w.requireKey("index", "object index 0x0001..0xFFFF");
    c.index = static_cast<std::uint16_t>(w.integer("index", 0x0001, 0xFFFF, "object index", 0));
    c.sub_index = static_cast<std::uint8_t>(w.integer("subindex", 0, 0xFF, "sub-index", 0));
    w.requireKey("size", "1, 2 or 4 bytes");
    const long long size = w.integer("size", 1, 4, "bytes", 0);
    if (size == 3) w.failValue("size", "1, 2 or 4 [bytes]");
    c.size = static_cast<std::uint8_t>(size);
    w.requireKey("value", "an integer that fits the size");
    const long long max = size == 4 ? 0xFFFFFFFFLL : (1LL << (8 * size)) - 1;
    // Negative values are written in two's complement of the size (e.g. -1 as 0xFFFF for size 2).
    const long long v = w.integer("value", -(max / 2) - 1, max, "fits " + std::to_string(size) + " byte(s)", 0);
    c.value = static_cast<std::uint32_t>(v < 0 ? v + max + 1 : v);
    c.what = w.string("what", w.path());
    out.push_back(c);
  }
  return out;
}

can::AnalogInputConfig readAnalog(const Section& s, const std::string& key) {
  const Section a = s.child(key, {"subindex", "gain", "offset", "min", "max"});
  can::AnalogInputConfig c;
  c.name = a.path();
  a.requireKey("subindex", "0x6401 channel 1..254");
  c.sub_index = static_cast<std::uint8_t>(a.integer("subindex", 1, 254, "0x6401 sub-index", 1));
  c.gain = a.requiredNumber("gain", anyNumber(), "SI unit per count");
  c.offset = a.number("offset", anyNumber(), "SI unit", 0.0);
  c.min = a.requiredNumber("min", anyNumber(), "SI unit");
  c.max = a.requiredNumber("max", anyNumber(), "SI unit");
  try {
    can::AnalogInput check(c);
  } catch (const std::invalid_argument& e) {
    a.fail(e.what());
  }
  return c;
}

// `identity: {vendor_id, product_code, revision, serial_number}` (each optional): 0x1018:01..04 expected.
can::DeviceIdentity readIdentity(const Section& s) {
  can::DeviceIdentity id;
  if (!s.has("identity")) return id;
  const Section i = s.child("identity", {"vendor_id", "product_code", "revision", "serial_number"});
  const char* keys[4] = {"vendor_id", "product_code", "revision", "serial_number"};
  for (unsigned k = 0; k < 4; ++k)
    if (i.has(keys[k]))
      id.expected[k] = static_cast<std::uint32_t>(
          i.integer(keys[k], 0, 0xFFFFFFFFLL, std::string("0x1018:0") + char('1' + k) + " UNSIGNED32", 0));
  return id;
}

// Every key in `required` must be mapped in exactly one of the PDOs.
void requireMapped(const Section& s, const std::string& key, const std::vector<can::PdoConfig>& pdos,
                   const std::vector<std::string>& required) {
  for (const std::string& r : required) {
    int n = 0;
    for (const auto& p : pdos)
      for (const auto& f : p.fields) n += f.key == r;
    if (n != 1) {
      std::string all;
      for (const std::string& x : required) all += (all.empty() ? "" : ", ") + x;
      s.fail(s.keyPath(key) + ": field '" + r + "' is mapped " + std::to_string(n) +
             " times: must be mapped exactly once (required keys: " + all + ")");
    }
  }
  for (const auto& p : pdos)
    for (const auto& f : p.fields)
      if (std::find(required.begin(), required.end(), f.key) == required.end() && f.key != "velocity_actual")
        s.fail(p.name + " field key = " + f.key + ": unknown; allowed: " + [&] {
          std::string all;
          for (const std::string& x : required) all += x + ", ";
          return all + "velocity_actual";
        }());
}

BenchYokeConfig readYoke(const Section& y, const std::string& name) {
  BenchYokeConfig c;
  c.yoke = name;
  c.can_interface = y.requiredString("can_interface");
  if (c.can_interface.empty()) y.failValue("can_interface", "an interface name (can0) or unix:<path>");
  c.bitrate = y.number("bitrate", closed(10e3, 1e6), "bit/s", c.bitrate);
  c.receive_deadline = y.number("receive_deadline", closed(1e-5, 0.1), "s", c.receive_deadline);
  c.sdo_timeout = y.number("sdo_timeout", closed(1e-3, 10.0), "s", c.sdo_timeout);
  c.boot_timeout = y.number("boot_timeout", closed(0.01, 600.0), "s", c.boot_timeout);

  const Section d = y.child("drive", {"node_id", "heartbeat_ms", "heartbeat_timeout", "master_heartbeat_consumer_ms",
                                      "rated_torque", "rated_current", "counts_per_rev", "velocity_per_count",
                                      "tpdos", "rpdos", "startup_sdo", "eds_file", "identity"});
  BenchDriveConfig& D = c.drive;
  d.requireKey("node_id", "1..127");
  D.node_id = static_cast<std::uint8_t>(d.integer("node_id", 1, 127, "CANopen node ID", 1));
  D.heartbeat_ms = static_cast<std::uint16_t>(d.integer("heartbeat_ms", 1, 65535, "ms", D.heartbeat_ms));
  D.heartbeat_timeout = d.number("heartbeat_timeout", nonNegative(), "s", 0.0);
  D.master_heartbeat_consumer_ms = static_cast<std::uint16_t>(
      d.integer("master_heartbeat_consumer_ms", 1, 65535, "ms", D.master_heartbeat_consumer_ms));
  D.scaling.rated_torque = d.requiredNumber("rated_torque", positive(), "N.m, motor side (0x6076 / 1000)");
  D.scaling.rated_current = d.requiredNumber("rated_current", positive(), "A (0x6075 / 1000)");
  D.scaling.counts_per_rev = d.requiredNumber("counts_per_rev", positive(), "counts per motor revolution");
  D.scaling.velocity_per_count = d.number("velocity_per_count", positive(), "counts/s per 0x606C unit", 1.0);
  D.tpdos = readPdos(d, "tpdos");
  D.rpdos = readPdos(d, "rpdos");
  requireMapped(d, "tpdos", D.tpdos, {"statusword", "mode_display", "position_actual", "torque_actual", "current_actual"});
  requireMapped(d, "rpdos", D.rpdos, {"controlword", "target_torque"});
  D.startup_sdo = readSdoWrites(d);
  D.eds_file = d.string("eds_file", "");
  D.identity = readIdentity(d);

  const Section s = y.child("sensor", {"node_id", "heartbeat_ms", "heartbeat_timeout", "tpdos", "torque_sensor",
                                       "potentiometer", "startup_sdo", "identity"});
  BenchSensorConfig& S = c.sensor;
  s.requireKey("node_id", "1..127");
  S.node_id = static_cast<std::uint8_t>(s.integer("node_id", 1, 127, "CANopen node ID", 0x11));
  if (S.node_id == D.node_id)
    s.fail(s.quote("node_id") + ": already the drive's node ID (" + d.quote("node_id") + "); each node needs its own");
  S.heartbeat_ms = static_cast<std::uint16_t>(s.integer("heartbeat_ms", 1, 65535, "ms", S.heartbeat_ms));
  S.heartbeat_timeout = s.number("heartbeat_timeout", nonNegative(), "s", 0.0);
  S.tpdos = readPdos(s, "tpdos");
  requireMapped(s, "tpdos", S.tpdos, {"torque_sensor", "potentiometer"});
  S.torque = readAnalog(s, "torque_sensor");
  S.potentiometer = readAnalog(s, "potentiometer");
  S.startup_sdo = readSdoWrites(s);
  S.identity = readIdentity(s);

  // One bus: no two PDOs may share a COB-ID (an RPDO on a TPDO's identifier would be read back as feedback).
  std::vector<can::PdoConfig> all = D.tpdos;
  all.insert(all.end(), S.tpdos.begin(), S.tpdos.end());
  all.insert(all.end(), D.rpdos.begin(), D.rpdos.end());
  for (const auto& p : all) {
    const std::uint32_t id = p.cob_id;
    const std::uint32_t node_ids[2] = {D.node_id, S.node_id};
    for (std::uint32_t n : node_ids)
      if (id == 0x80 + n)
        y.fail(p.name + ".cob_id = " + std::to_string(id) + ": is the EMCY COB-ID of node " + std::to_string(n));
  }
  try {
    can::compilePdoSet(all);
  } catch (const std::invalid_argument& e) {
    y.fail(e.what());
  }
  return c;
}

}  // namespace

const BenchYokeConfig& BenchConfig::yoke(const std::string& name, const std::string& source) const {
  const auto it = yokes.find(name);
  if (it != yokes.end()) return it->second;
  std::string names;
  for (const auto& y : yokes) names += (names.empty() ? "" : ", ") + y.first;
  throw ConfigError(source + ": yokes." + name + ": no such yoke; the file has: " + names);
}

BenchConfig parseBenchConfig(const YAML::Node& node, const std::string& source) {
  const Section top(node, source, "", {"master", "yokes"});
  BenchConfig c;
  const Section m = top.child("master", {"node_id", "heartbeat_ms"});
  c.master_node_id = static_cast<std::uint8_t>(m.integer("node_id", 1, 127, "CANopen node ID", c.master_node_id));
  c.master_heartbeat_ms = static_cast<std::uint16_t>(m.integer("heartbeat_ms", 1, 65535, "ms", c.master_heartbeat_ms));
  top.requireKey("yokes", "a mapping yoke name -> its bus");
  const YAML::Node yokes = node["yokes"];
  if (!yokes.IsMap() || yokes.size() == 0) top.failValue("yokes", "a mapping yoke name -> its bus, e.g. pilot:");
  std::vector<std::string> names;
  for (auto it = yokes.begin(); it != yokes.end(); ++it) names.push_back(it->first.Scalar());
  const Section ys = top.child("yokes", names);
  const std::vector<std::string> yoke_keys{"can_interface", "bitrate", "receive_deadline", "sdo_timeout",
                                           "boot_timeout", "drive", "sensor"};
  for (const std::string& n : names) {
    BenchYokeConfig y = readYoke(ys.child(n, yoke_keys), n);
    if (y.drive.node_id == c.master_node_id || y.sensor.node_id == c.master_node_id)
      ys.fail("yokes." + n + ": a node ID equals master.node_id = " + std::to_string(c.master_node_id));
    // The drive's consumer of the master must allow at least one missed master heartbeat.
    if (y.drive.master_heartbeat_consumer_ms <= c.master_heartbeat_ms)
      ys.fail("yokes." + n + ".drive.master_heartbeat_consumer_ms = " +
              std::to_string(y.drive.master_heartbeat_consumer_ms) + ": must be > master.heartbeat_ms = " +
              std::to_string(c.master_heartbeat_ms) + " [ms]");
    c.yokes[n] = y;
  }
  for (const auto& a : c.yokes)
    for (const auto& b : c.yokes)
      if (a.first < b.first && a.second.can_interface == b.second.can_interface)
        top.fail("yokes." + b.first + ".can_interface = " + b.second.can_interface + ": already used by yokes." +
                 a.first + "; each yoke needs its own bus at 1 kHz (docs/can.md, bus load)");
  return c;
}

BenchConfig loadBenchConfig(const std::string& path) { return parseBenchConfig(loadYamlFile(path), path); }

BenchConfig parseBenchConfigText(const std::string& yaml_text, const std::string& source) {
  YAML::Node n;
  try {
    n = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": YAML syntax error: " + e.what());
  }
  return parseBenchConfig(n, source);
}

std::vector<can::SdoWrite> benchDriveStartupWrites(const BenchConfig& bench, const BenchYokeConfig& yoke,
                                                   const YokeConfig& yc) {
  can::DriveScaling sc = yoke.drive.scaling;
  sc.gear_ratio = yc.plant.gear_ratio;
  const can::DriveUnits units(sc);
  // The drive's current limit is the current of the hard torque clamp (C / (n kt)), not the monitor's
  // peak_current: the monitor must still see a current above its limit to trip.
  const double clamp_current = yc.safety.hard_torque_clamp / (yc.plant.gear_ratio * yc.motor_kt);
  std::uint16_t max_torque = 0, max_current = 0;
  try {
    max_torque = units.maxTorque(yc.safety.hard_torque_clamp);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("config/yoke.yaml: safety.hard_torque_clamp = " + std::to_string(yc.safety.hard_torque_clamp) +
                      " N.m: does not fit the drive's 0x6072 (yokes." + yoke.yoke + ".drive.rated_torque): " + e.what());
  }
  try {
    max_current = units.maxCurrent(clamp_current);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("config/yoke.yaml: safety.hard_torque_clamp / (gear_ratio motor_kt) = " +
                      std::to_string(clamp_current) + " A: does not fit the drive's 0x6073 (yokes." + yoke.yoke +
                      ".drive.rated_current): " + e.what());
  }
  std::vector<can::SdoWrite> w = yoke.drive.startup_sdo;
  const auto safety = can::driveSafetyWrites(bench.master_node_id, yoke.drive.master_heartbeat_consumer_ms,
                                             yoke.drive.heartbeat_ms, max_torque, max_current);
  w.insert(w.end(), safety.begin(), safety.end());
  return w;
}

}  // namespace active_yoke
