// A device's EDS (CiA 306 electronic data sheet, an INI file) and the check of a drive configuration against it:
// each object the start-up writes and each object the PDO mapping uses must exist, with a data type of the
// configured size and an access that allows the use (written by SDO: rw/wo/rww/rwr; sent in a TPDO: readable;
// received in an RPDO: writable). What CANopen users expect of a configuration tool: a drive model mapped
// wrongly in config/bench.yaml is refused at start-up with the object named, before any frame is sent.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "active_yoke/core/can/pdo_mapping.h"
#include "active_yoke/core/can/sdo_sequence.h"

namespace active_yoke {
namespace can {

struct EdsEntry {
  std::uint16_t data_type = 0;  // CiA 301 data type index (0x0005 UNSIGNED8, 0x0006 UNSIGNED16, ...)
  std::string access;           // ro, wo, rw, rwr, rww, const (lower case)
  std::string name;             // ParameterName
  std::string default_value;    // DefaultValue as written ("" if none; may be "$NODEID+0x180")
};

class Eds {
 public:
  // Parses INI text: sections [XXXX] (a VAR at sub-index 0) and [XXXXsubY], keys DataType, AccessType,
  // ParameterName, ObjectType, DefaultValue. Throws std::invalid_argument naming `source`, the line and what is wrong.
  static Eds parse(const std::string& text, const std::string& source);
  // Reads the file; throws std::runtime_error naming the path if it cannot be read.
  static Eds load(const std::string& path);

  const EdsEntry* find(std::uint16_t index, std::uint8_t sub_index) const;
  // The object's DefaultValue as a plain number (C notation); false if absent or not a plain number.
  bool defaultValue(std::uint16_t index, std::uint8_t sub_index, std::uint32_t& out) const;
  std::size_t size() const { return entries_.size(); }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::map<std::pair<std::uint16_t, std::uint8_t>, EdsEntry> entries_;
};

// Size [bytes] of a CiA 301 basic data type (BOOLEAN, INTEGER8..32, UNSIGNED8..32); 0 for others.
unsigned edsDataTypeSize(std::uint16_t data_type);

// The CiA 402 object behind each PDO key of config/bench.yaml (statusword -> 0x6041, ...); false if unknown.
bool cia402ObjectOfPdoKey(const std::string& key, std::uint16_t& index);

// Every problem found, one message each ("node 1 0x6060:00 (modes of operation = ...): not in <eds>"),
// empty when the configuration fits the EDS.
std::vector<std::string> checkAgainstEds(const Eds& eds, std::uint8_t node_id, const std::vector<SdoWrite>& writes,
                                         const std::vector<PdoConfig>& tpdos, const std::vector<PdoConfig>& rpdos);

}  // namespace can
}  // namespace active_yoke
