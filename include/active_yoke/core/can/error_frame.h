// Decoding of SocketCAN error frames (CAN_ERR_FLAG set; classes in linux/can/error.h). The controller's
// state (active, warning, passive, bus-off) and the events (no ACK, TX timeout, overflow, restart) are what
// the hardware layer acts on: bus-off and TX timeout are fatal for the cycle, the rest are reported.
#pragma once

#include <cstddef>
#include <cstdint>

#include "active_yoke/core/can/can_frame.h"

namespace active_yoke {
namespace can {

// Error classes the CAN_RAW socket subscribes to (CAN_RAW_ERR_FILTER).
std::uint32_t defaultErrorMask();

struct CanErrorInfo {
  bool bus_off = false;           // CAN_ERR_BUSOFF: the controller left the bus
  bool error_passive = false;     // CAN_ERR_CRTL_{RX,TX}_PASSIVE
  bool error_warning = false;     // CAN_ERR_CRTL_{RX,TX}_WARNING
  bool rx_overflow = false;       // CAN_ERR_CRTL_RX_OVERFLOW: controller receive buffer overflow
  bool tx_overflow = false;       // CAN_ERR_CRTL_TX_OVERFLOW
  bool back_to_active = false;    // CAN_ERR_CRTL_ACTIVE (newer kernels)
  bool no_ack = false;            // CAN_ERR_ACK: nobody acknowledged (no other node on the bus)
  bool tx_timeout = false;        // CAN_ERR_TX_TIMEOUT
  bool restarted = false;         // CAN_ERR_RESTARTED: the controller came back after bus-off
  bool lost_arbitration = false;  // CAN_ERR_LOSTARB
  bool protocol = false;          // CAN_ERR_PROT: protocol violation (stuff, form, bit error)
  bool transceiver = false;       // CAN_ERR_TRX
  bool bus_error = false;         // CAN_ERR_BUSERROR
  // bus-off or TX timeout: the bus cannot carry the cycle any more; never re-enable torque by itself.
  bool fatal() const { return bus_off || tx_timeout; }
};

// False when `frame` is not an error frame (info then left all false).
bool decodeErrorFrame(const CanFrame& frame, CanErrorInfo& info);

// Readable summary ("bus-off; error-passive (tx)") into `buf` (always NUL-terminated); returns `buf`.
const char* describeErrorFrame(const CanFrame& frame, char* buf, std::size_t size);

// Builds an error frame as the kernel would (DLC 8), for tests and for the hub's fault injection.
CanFrame makeErrorFrame(std::uint32_t error_class, std::uint8_t controller_status = 0);

}  // namespace can
}  // namespace active_yoke
