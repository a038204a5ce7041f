// CiA 301 identity object 0x1018 (sub 1 vendor ID, 2 product code, 3 revision number, 4 serial number): what the
// configuration expects of a node (config/bench.yaml `identity`, or the DefaultValue of [1018subN] in the
// node's EDS), and the check of what the node answers. Issue 18 item 7: a start-up against another device than
// the configured one (another drive model on the same node ID, a module swapped) is refused naming the node,
// the sub-index, the value read and the one expected, before the drive is configured or enabled.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace active_yoke {
namespace can {

class Eds;

// The virtual devices' vendor ID (0x1018:01 of VirtualCanDrive, VirtualSensorModule): not one CiA assigned, so
// that no real device matches it by accident.
constexpr std::uint32_t kVirtualVendorId = 0x00A1E0E0;

struct DeviceIdentity {
  // Index 0 = 0x1018:01 vendor ID ... 3 = 0x1018:04 serial number; an empty entry is not checked.
  std::array<std::optional<std::uint32_t>, 4> expected;

  bool empty() const;
  // `this` where set, else `fallback`'s (the configuration wins over the EDS).
  DeviceIdentity orElse(const DeviceIdentity& fallback) const;
};

// The name of 0x1018:sub (1..4): "vendor ID", "product code", "revision number", "serial number".
const char* identityFieldName(unsigned sub);

// Vendor ID, product code and revision number from the DefaultValue of [1018sub1..3] of an EDS (the serial
// number is the device's own, never the EDS's); entries without a plain number ($NODEID...) are not taken.
DeviceIdentity identityFromEds(const Eds& eds);

// "" if `read` is what 0x1018:sub should be, else e.g. "node 1 0x1018:02 (product code) = 0x00000193, expected
// 0x00000192 (drive.identity.product_code)". `what_key` names where the expectation came from.
std::string identityMismatch(std::uint8_t node_id, unsigned sub, std::uint32_t read, const DeviceIdentity& id,
                             const std::string& what_key);

}  // namespace can
}  // namespace active_yoke
