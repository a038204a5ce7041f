#include "active_yoke/core/can/error_frame.h"

#include <linux/can/error.h>

#include <cstdio>
#include <cstring>

namespace active_yoke {
namespace can {

std::uint32_t defaultErrorMask() {
  return CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED |
         CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_BUSERROR;
}

bool decodeErrorFrame(const CanFrame& frame, CanErrorInfo& info) {
  info = CanErrorInfo{};
  if (!isErrorFrame(frame)) return false;
  const std::uint32_t cls = frame.can_id & CAN_ERR_MASK;
  info.tx_timeout = cls & CAN_ERR_TX_TIMEOUT;
  info.lost_arbitration = cls & CAN_ERR_LOSTARB;
  info.protocol = cls & CAN_ERR_PROT;
  info.transceiver = cls & CAN_ERR_TRX;
  info.no_ack = cls & CAN_ERR_ACK;
  info.bus_off = cls & CAN_ERR_BUSOFF;
  info.bus_error = cls & CAN_ERR_BUSERROR;
  info.restarted = cls & CAN_ERR_RESTARTED;
  if (cls & CAN_ERR_CRTL) {
    const std::uint8_t c = frame.len > 1 ? frame.data[1] : 0;
    info.rx_overflow = c & CAN_ERR_CRTL_RX_OVERFLOW;
    info.tx_overflow = c & CAN_ERR_CRTL_TX_OVERFLOW;
    info.error_warning = c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING);
    info.error_passive = c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE);
#ifdef CAN_ERR_CRTL_ACTIVE
    info.back_to_active = c & CAN_ERR_CRTL_ACTIVE;
#endif
  }
  return true;
}

const char* describeErrorFrame(const CanFrame& frame, char* buf, std::size_t size) {
  if (size == 0) return buf;
  buf[0] = '\0';
  CanErrorInfo e;
  if (!decodeErrorFrame(frame, e)) {
    std::snprintf(buf, size, "not an error frame");
    return buf;
  }
  std::size_t used = 0;
  auto add = [&](bool on, const char* text) {
    if (!on || used + 1 >= size) return;
    const int n = std::snprintf(buf + used, size - used, "%s%s", used ? "; " : "", text);
    if (n > 0) used += static_cast<std::size_t>(n) < size - used ? static_cast<std::size_t>(n) : size - used - 1;
  };
  add(e.bus_off, "bus-off");
  add(e.tx_timeout, "TX timeout");
  add(e.error_passive, "error-passive");
  add(e.error_warning, "error-warning");
  add(e.rx_overflow, "controller RX overflow");
  add(e.tx_overflow, "controller TX overflow");
  add(e.back_to_active, "back to error-active");
  add(e.no_ack, "no ACK (no other node on the bus?)");
  add(e.restarted, "controller restarted");
  add(e.lost_arbitration, "lost arbitration");
  add(e.protocol, "protocol violation");
  add(e.transceiver, "transceiver problem");
  add(e.bus_error, "bus error");
  if (used == 0) std::snprintf(buf, size, "error frame without class bits");
  return buf;
}

CanFrame makeErrorFrame(std::uint32_t error_class, std::uint8_t controller_status) {
  CanFrame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = CAN_ERR_FLAG | (error_class & CAN_ERR_MASK);
  f.len = CAN_ERR_DLC;
  f.data[1] = controller_status;
  return f;
}

}  // namespace can
}  // namespace active_yoke
