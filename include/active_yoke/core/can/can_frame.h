// One classic CAN frame in the Linux SocketCAN layout (struct can_frame of linux/can.h, 16 bytes): what
// CAN_RAW reads and writes, and what the unix:<path> hub transport carries, one frame per datagram. Using the
// kernel's own struct means a frame is sent as it is, with no conversion on either transport.
#pragma once

#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>

namespace active_yoke {
namespace can {

using CanFrame = ::can_frame;
static_assert(sizeof(CanFrame) == 16, "struct can_frame must be the 16-byte CAN_MTU layout");
static_assert(CAN_MTU == 16, "classic CAN MTU");

constexpr std::uint32_t kStandardIdMask = CAN_SFF_MASK;  // 11-bit identifier
constexpr std::uint32_t kExtendedIdMask = CAN_EFF_MASK;  // 29-bit identifier

inline bool isExtended(const CanFrame& f) { return (f.can_id & CAN_EFF_FLAG) != 0; }
inline bool isRemote(const CanFrame& f) { return (f.can_id & CAN_RTR_FLAG) != 0; }
inline bool isErrorFrame(const CanFrame& f) { return (f.can_id & CAN_ERR_FLAG) != 0; }

// The identifier without flags (11 or 29 bits).
inline std::uint32_t frameId(const CanFrame& f) {
  return f.can_id & (isExtended(f) ? kExtendedIdMask : kStandardIdMask);
}

// A standard (11-bit) data frame; bytes beyond the first 8 are ignored, unused data bytes are zero.
inline CanFrame makeFrame(std::uint32_t id, const std::uint8_t* data, std::size_t len) {
  CanFrame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = id & kStandardIdMask;
  f.len = static_cast<std::uint8_t>(len > 8 ? 8 : len);
  if (f.len > 0) std::memcpy(f.data, data, f.len);
  return f;
}

inline CanFrame makeFrame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  std::uint8_t buf[8] = {0};
  std::size_t n = 0;
  for (std::uint8_t b : bytes) {
    if (n == 8) break;
    buf[n++] = b;
  }
  return makeFrame(id, buf, n);
}

// Same identifier (with flags), length and the first `len` data bytes.
inline bool sameFrame(const CanFrame& a, const CanFrame& b) {
  if (a.can_id != b.can_id || a.len != b.len) return false;
  if (isRemote(a)) return true;
  return std::memcmp(a.data, b.data, a.len > 8 ? 8 : a.len) == 0;
}

// Little-endian field access (CANopen is little-endian on the wire).
inline std::uint16_t getU16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t getU32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline void putU16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void putU32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
  p[2] = static_cast<std::uint8_t>(v >> 16);
  p[3] = static_cast<std::uint8_t>(v >> 24);
}

// Where protocol objects put the frames they produce. CanTransport and the test's ScriptedBus implement it.
// send() must not block; false means the frame was not sent (queue full, closed, or an unexpected frame).
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual bool send(const CanFrame& frame) = 0;
};

}  // namespace can
}  // namespace active_yoke
