#include "active_yoke/core/can/identity.h"

#include <cstdio>

#include "active_yoke/core/can/eds.h"

namespace active_yoke {
namespace can {

bool DeviceIdentity::empty() const {
  for (const auto& e : expected)
    if (e) return false;
  return true;
}

DeviceIdentity DeviceIdentity::orElse(const DeviceIdentity& fallback) const {
  DeviceIdentity r = *this;
  for (std::size_t i = 0; i < r.expected.size(); ++i)
    if (!r.expected[i]) r.expected[i] = fallback.expected[i];
  return r;
}

const char* identityFieldName(unsigned sub) {
  switch (sub) {
    case 1: return "vendor ID";
    case 2: return "product code";
    case 3: return "revision number";
    case 4: return "serial number";
    default: return "?";
  }
}

DeviceIdentity identityFromEds(const Eds& eds) {
  DeviceIdentity id;
  for (unsigned sub = 1; sub <= 3; ++sub) {
    std::uint32_t v = 0;
    if (eds.defaultValue(0x1018, static_cast<std::uint8_t>(sub), v)) id.expected[sub - 1] = v;
  }
  return id;
}

std::string identityMismatch(std::uint8_t node_id, unsigned sub, std::uint32_t read, const DeviceIdentity& id,
                             const std::string& what_key) {
  if (sub < 1 || sub > 4 || !id.expected[sub - 1] || *id.expected[sub - 1] == read) return "";
  char buf[200];
  std::snprintf(buf, sizeof buf, "node %u 0x1018:%02X (%s) = 0x%08X, expected 0x%08X (%s)", node_id, sub,
                identityFieldName(sub), read, *id.expected[sub - 1], what_key.c_str());
  return buf;
}

}  // namespace can
}  // namespace active_yoke
