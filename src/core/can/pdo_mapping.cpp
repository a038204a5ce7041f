#include "active_yoke/core/can/pdo_mapping.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace active_yoke {
namespace can {
namespace {

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%03X", v);
  return buf;
}

std::string where(const PdoConfig& c) { return "pdo '" + c.name + "'"; }

}  // namespace

bool pdoTypeInfo(const std::string& type, unsigned& length, bool& is_signed) {
  struct T {
    const char* name;
    unsigned length;
    bool is_signed;
  };
  static const T kTypes[] = {{"int8", 1, true},   {"uint8", 1, false}, {"int16", 2, true},
                             {"uint16", 2, false}, {"int32", 4, true},  {"uint32", 4, false}};
  for (const T& t : kTypes) {
    if (type == t.name) {
      length = t.length;
      is_signed = t.is_signed;
      return true;
    }
  }
  return false;
}

const char* pdoAllowedTypes() { return "int8, uint8, int16, uint16, int32, uint32"; }

PdoCodec::PdoCodec(const PdoConfig& c) : name_(c.name), cob_id_(c.cob_id) {
  const std::uint32_t id = c.cob_id;
  if (id == 0 || id > 0x7FF) {
    throw std::invalid_argument(where(c) + " cob_id = " + hex(id) + ": allowed 0x001..0x7FF (11-bit)");
  }
  if (id == 0x080 || (id >= 0x580 && id <= 0x67F) || (id >= 0x700 && id <= 0x77F)) {
    throw std::invalid_argument(where(c) + " cob_id = " + hex(id) +
                                ": reserved for SYNC (0x080), SDO (0x580..0x67F) or heartbeat (0x700..0x77F)");
  }
  if (c.fields.empty() || c.fields.size() > kMaxFields) {
    throw std::invalid_argument(where(c) + " has " + std::to_string(c.fields.size()) +
                                " fields: allowed 1..8");
  }
  count_ = c.fields.size();
  std::uint8_t used = 0;  // one bit per data byte
  for (std::size_t i = 0; i < count_; ++i) {
    const PdoFieldConfig& f = c.fields[i];
    const std::string w = where(c) + " field '" + f.key + "'";
    if (f.key.empty()) throw std::invalid_argument(where(c) + " field " + std::to_string(i) + " has an empty key");
    for (std::size_t j = 0; j < i; ++j) {
      if (c.fields[j].key == f.key) throw std::invalid_argument(w + " appears twice: keys must be unique");
    }
    unsigned len = 0;
    bool is_signed = false;
    if (!pdoTypeInfo(f.type, len, is_signed)) {
      throw std::invalid_argument(w + " type = '" + f.type + "': unknown; allowed: " + pdoAllowedTypes());
    }
    if (f.byte_offset + len > 8) {
      throw std::invalid_argument(w + " byte_offset = " + std::to_string(f.byte_offset) + " with " + f.type +
                                  " (" + std::to_string(len) + " bytes) ends at byte " +
                                  std::to_string(f.byte_offset + len) + ": a CAN frame has 8 data bytes");
    }
    if (!std::isfinite(f.scale) || f.scale == 0.0) {
      throw std::invalid_argument(w + " scale = " + std::to_string(f.scale) + ": must be finite and non-zero");
    }
    const std::uint8_t bits = static_cast<std::uint8_t>(((1u << len) - 1u) << f.byte_offset);
    if (used & bits) {
      throw std::invalid_argument(w + " byte_offset = " + std::to_string(f.byte_offset) + " (" + f.type +
                                  ") overlaps another field of the PDO");
    }
    used |= bits;
    Field& d = fields_[i];
    d.offset = static_cast<std::uint8_t>(f.byte_offset);
    d.length = static_cast<std::uint8_t>(len);
    d.is_signed = is_signed;
    d.scale = f.scale;
    d.inv_scale = 1.0 / f.scale;
    const unsigned bits_n = 8 * len;
    d.min_raw = is_signed ? -(std::int64_t{1} << (bits_n - 1)) : 0;
    d.max_raw = is_signed ? (std::int64_t{1} << (bits_n - 1)) - 1 : (std::int64_t{1} << bits_n) - 1;
    keys_[i] = f.key;
    if (f.byte_offset + len > length_) length_ = static_cast<std::uint8_t>(f.byte_offset + len);
  }
}

int PdoCodec::fieldIndex(const std::string& key) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (keys_[i] == key) return static_cast<int>(i);
  }
  return -1;
}

std::int64_t PdoCodec::raw(const CanFrame& frame, std::size_t i) const {
  const Field& f = fields_[i];
  std::uint64_t u = 0;
  for (std::uint8_t b = 0; b < f.length; ++b) u |= static_cast<std::uint64_t>(frame.data[f.offset + b]) << (8 * b);
  if (f.is_signed) {
    const std::uint64_t sign = std::uint64_t{1} << (8 * f.length - 1);
    return static_cast<std::int64_t>((u ^ sign) - sign);
  }
  return static_cast<std::int64_t>(u);
}

bool PdoCodec::decode(const CanFrame& frame, double* values, std::size_t n) const {
  // A PDO longer than its mapping is refused too (CiA 301: the lengths must agree; a longer one means another
  // mapping, or a spoofed frame). Flags in can_id make it differ too.
  if (frame.can_id != cob_id_ || frame.len != length_) return false;
  const std::size_t m = n < count_ ? n : count_;
  for (std::size_t i = 0; i < m; ++i) values[i] = static_cast<double>(raw(frame, i)) * fields_[i].scale;
  return true;
}

bool PdoCodec::encode(const double* values, std::size_t n, CanFrame& out, std::uint32_t* saturated) const {
  std::memset(&out, 0, sizeof out);
  out.can_id = cob_id_;
  out.len = length_;
  if (saturated != nullptr) *saturated = 0;
  if (n < count_) return false;
  bool ok = true;
  for (std::size_t i = 0; i < count_; ++i) {
    const Field& f = fields_[i];
    std::int64_t r = 0;
    const double v = values[i];
    if (!std::isfinite(v)) {
      ok = false;
    } else {
      const double x = std::nearbyint(v * f.inv_scale);
      if (x < static_cast<double>(f.min_raw)) {
        r = f.min_raw;
        if (saturated != nullptr) *saturated |= 1u << i;
      } else if (x > static_cast<double>(f.max_raw)) {
        r = f.max_raw;
        if (saturated != nullptr) *saturated |= 1u << i;
      } else {
        r = static_cast<std::int64_t>(x);
      }
    }
    const std::uint64_t u = static_cast<std::uint64_t>(r);
    for (std::uint8_t b = 0; b < f.length; ++b) out.data[f.offset + b] = static_cast<std::uint8_t>(u >> (8 * b));
  }
  return ok;
}

std::vector<PdoCodec> compilePdoSet(const std::vector<PdoConfig>& configs) {
  std::vector<PdoCodec> out;
  out.reserve(configs.size());
  for (std::size_t i = 0; i < configs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (configs[j].cob_id == configs[i].cob_id) {
        throw std::invalid_argument(where(configs[i]) + " cob_id = " + hex(configs[i].cob_id) +
                                    ": already used by pdo '" + configs[j].name + "'; each PDO needs its own COB-ID");
      }
      if (configs[j].name == configs[i].name) {
        throw std::invalid_argument(where(configs[i]) + " appears twice: PDO names must be unique");
      }
    }
    out.emplace_back(configs[i]);
  }
  return out;
}

}  // namespace can
}  // namespace active_yoke
