// CiA 301 emergency (EMCY) messages: 0x80 + node, 8 bytes = error code (LE), error register (0x1001),
// five manufacturer-specific bytes. Error code 0x0000 is "error reset": the node's fault went away.
#pragma once

#include <cstddef>
#include <cstdint>

#include "active_yoke/core/can/can_frame.h"

namespace active_yoke {
namespace can {

struct EmcyMessage {
  std::uint8_t node_id = 0;
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::uint8_t vendor[5] = {0, 0, 0, 0, 0};
  bool isErrorReset() const { return error_code == 0; }
};

// True for a well-formed EMCY (COB-ID 0x081..0x0FF, DLC 8, not remote).
bool decodeEmcy(const CanFrame& frame, EmcyMessage& out);
CanFrame emcyFrame(const EmcyMessage& m);

// CiA 301 / CiA 402 text of an error code: the exact entry where the standard names it, else its class
// ("current, device output side"), else "manufacturer-specific" / "unknown".
const char* emcyCodeText(std::uint16_t error_code);

// "node 1 EMCY 0x2310 (continuous over-current) register 0x03 [generic, current] vendor 00 00 00 00 00"
// into buf, always NUL-terminated; returns buf.
const char* describeEmcy(const EmcyMessage& m, char* buf, std::size_t size);

}  // namespace can
}  // namespace active_yoke
