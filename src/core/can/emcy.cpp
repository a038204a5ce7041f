#include "active_yoke/core/can/emcy.h"

#include <cstdio>
#include <cstring>

#include "active_yoke/core/can/cob_id.h"

namespace active_yoke {
namespace can {
namespace {

struct CodeText {
  std::uint16_t code;
  std::uint16_t mask;  // the bits of `code` that must match
  const char* text;
};

// Most specific first: exact codes, then 0xXX00 classes, then 0xX000 groups (CiA 301 table 21, CiA 402).
constexpr CodeText kCodes[] = {
    {0x0000, 0xFFFF, "error reset or no error"},
    {0x1000, 0xFFFF, "generic error"},
    {0x2310, 0xFFFF, "continuous over-current"},
    {0x2320, 0xFFFF, "short circuit at the outputs"},
    {0x3210, 0xFFFF, "DC link over-voltage"},
    {0x3220, 0xFFFF, "DC link under-voltage"},
    {0x4310, 0xFFFF, "drive over-temperature"},
    {0x7121, 0xFFFF, "motor blocked"},
    {0x7305, 0xFFFF, "incremental sensor 1 fault"},
    {0x8110, 0xFFFF, "CAN overrun (objects lost)"},
    {0x8120, 0xFFFF, "CAN in error-passive mode"},
    {0x8130, 0xFFFF, "life guard or heartbeat error"},
    {0x8140, 0xFFFF, "recovered from bus-off"},
    {0x8150, 0xFFFF, "CAN-ID collision"},
    {0x8210, 0xFFFF, "PDO not processed due to length error"},
    {0x8220, 0xFFFF, "PDO length exceeded"},
    {0x8230, 0xFFFF, "DAM MPDO not processed, destination object not available"},
    {0x8240, 0xFFFF, "unexpected SYNC data length"},
    {0x8250, 0xFFFF, "RPDO timeout"},
    {0x8611, 0xFFFF, "following error"},
    {0x2100, 0xFF00, "current, device input side"},
    {0x2200, 0xFF00, "current inside the device"},
    {0x2300, 0xFF00, "current, device output side"},
    {0x3100, 0xFF00, "mains voltage"},
    {0x3200, 0xFF00, "voltage inside the device"},
    {0x3300, 0xFF00, "output voltage"},
    {0x4100, 0xFF00, "ambient temperature"},
    {0x4200, 0xFF00, "device temperature"},
    {0x6100, 0xFF00, "internal software"},
    {0x6200, 0xFF00, "user software"},
    {0x6300, 0xFF00, "data set"},
    {0x8100, 0xFF00, "communication"},
    {0x8200, 0xFF00, "protocol error"},
    {0xFF00, 0xFF00, "device-specific"},
    {0x2000, 0xF000, "current"},
    {0x3000, 0xF000, "voltage"},
    {0x4000, 0xF000, "temperature"},
    {0x5000, 0xF000, "device hardware"},
    {0x6000, 0xF000, "device software"},
    {0x7000, 0xF000, "additional modules"},
    {0x8000, 0xF000, "monitoring"},
    {0x9000, 0xF000, "external error"},
    {0xF000, 0xF000, "additional functions"},
};

constexpr const char* kRegisterBits[8] = {"generic", "current", "voltage", "temperature",
                                          "communication", "device profile", "reserved", "manufacturer"};

}  // namespace

bool decodeEmcy(const CanFrame& frame, EmcyMessage& out) {
  if (isErrorFrame(frame) || isExtended(frame) || isRemote(frame)) return false;
  const std::uint32_t id = frameId(frame);
  if (functionCode(id) != kEmcyBase || !validNodeId(nodeIdOf(id)) || frame.len != 8) return false;
  out.node_id = nodeIdOf(id);
  out.error_code = getU16(frame.data);
  out.error_register = frame.data[2];
  std::memcpy(out.vendor, frame.data + 3, 5);
  return true;
}

CanFrame emcyFrame(const EmcyMessage& m) {
  std::uint8_t d[8];
  putU16(d, m.error_code);
  d[2] = m.error_register;
  std::memcpy(d + 3, m.vendor, 5);
  return makeFrame(emcyCobId(m.node_id), d, 8);
}

const char* emcyCodeText(std::uint16_t error_code) {
  for (const CodeText& c : kCodes) {
    if ((error_code & c.mask) == c.code) return c.text;
  }
  return "unknown";
}

const char* describeEmcy(const EmcyMessage& m, char* buf, std::size_t size) {
  if (size == 0) return buf;
  char bits[96] = "";
  std::size_t used = 0;
  for (int b = 0; b < 8; ++b) {
    if (!(m.error_register & (1u << b))) continue;
    const int n = std::snprintf(bits + used, sizeof bits - used, "%s%s", used ? ", " : "", kRegisterBits[b]);
    if (n > 0 && used + static_cast<std::size_t>(n) < sizeof bits) used += static_cast<std::size_t>(n);
  }
  std::snprintf(buf, size, "node %u EMCY 0x%04X (%s) register 0x%02X [%s] vendor %02X %02X %02X %02X %02X",
                m.node_id, m.error_code, emcyCodeText(m.error_code), m.error_register, bits, m.vendor[0],
                m.vendor[1], m.vendor[2], m.vendor[3], m.vendor[4]);
  return buf;
}

}  // namespace can
}  // namespace active_yoke
