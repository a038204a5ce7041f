// PDO packing from a plain mapping (what config/bench.yaml will hold per PDO): a COB-ID and up to 8 fields,
// each with a byte offset, an integer type (its length and signedness) and a scale to SI units.
// Validated once at start-up (PdoCodec's constructor, compilePdoSet), then encode/decode are allocation-free
// and branch only on the field count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "active_yoke/core/can/can_frame.h"

namespace active_yoke {
namespace can {

struct PdoFieldConfig {
  std::string key;           // name of the value, e.g. "statusword", "position_actual"
  std::string type;          // "int8", "uint8", "int16", "uint16", "int32", "uint32" (little-endian)
  unsigned byte_offset = 0;  // first byte in the frame, 0..7
  double scale = 1.0;        // SI value per count (value = raw * scale), finite, != 0
};

struct PdoConfig {
  std::string name;         // e.g. "drive_tpdo1", used in error messages
  std::uint32_t cob_id = 0;  // 11-bit COB-ID
  std::vector<PdoFieldConfig> fields;
};

// Length [bytes] and signedness of a type name; false for an unknown name.
bool pdoTypeInfo(const std::string& type, unsigned& length, bool& is_signed);
const char* pdoAllowedTypes();  // "int8, uint8, int16, uint16, int32, uint32"

class PdoCodec {
 public:
  static constexpr std::size_t kMaxFields = 8;

  // Throws std::invalid_argument naming the PDO, the field key, the value and what is allowed: unknown
  // type, a field past byte 8, overlapping fields, duplicate keys, zero/non-finite scale, no fields, a
  // COB-ID outside 0x001..0x7FF or on a reserved service (NMT 0x000, SYNC 0x080, SDO 0x580..0x67F,
  // heartbeat 0x700..0x77F).
  explicit PdoCodec(const PdoConfig& config);

  std::uint32_t cobId() const { return cob_id_; }
  std::uint8_t length() const { return length_; }  // DLC: the end of the last mapped byte
  std::size_t fieldCount() const { return count_; }
  const std::string& name() const { return name_; }
  // Index of `key`, -1 if absent (start-up use: it compares strings).
  int fieldIndex(const std::string& key) const;
  const std::string& key(std::size_t i) const { return keys_[i]; }

  // values[i] = raw_i * scale_i for i < min(n, fieldCount()). False (values untouched) if the frame is not
  // this PDO (COB-ID, remote, error frame) or shorter than length() (a malformed PDO, CiA 301 EMCY 0x8210).
  bool decode(const CanFrame& frame, double* values, std::size_t n) const;
  // The raw integer of field i (sign-extended for signed types); frame assumed valid.
  std::int64_t raw(const CanFrame& frame, std::size_t i) const;

  // Packs round(values[i] / scale_i), saturated to the type's range (bit i of *saturated set), into a frame
  // of this COB-ID and length. A non-finite value is packed as 0 and makes the result false: the caller must
  // not send such a frame. n must be >= fieldCount() (else false).
  bool encode(const double* values, std::size_t n, CanFrame& out, std::uint32_t* saturated = nullptr) const;

 private:
  struct Field {
    std::uint8_t offset;
    std::uint8_t length;
    bool is_signed;
    double scale;
    double inv_scale;
    std::int64_t min_raw;
    std::int64_t max_raw;
  };
  std::string name_;
  std::uint32_t cob_id_ = 0;
  std::uint8_t length_ = 0;
  std::size_t count_ = 0;
  Field fields_[kMaxFields] = {};
  std::string keys_[kMaxFields];
};

// Compiles a set of PDOs of one bus; throws std::invalid_argument for duplicate COB-IDs or names in
// addition to each PDO's own checks.
std::vector<PdoCodec> compilePdoSet(const std::vector<PdoConfig>& configs);

}  // namespace can
}  // namespace active_yoke
