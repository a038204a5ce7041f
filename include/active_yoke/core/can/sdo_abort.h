// CiA 301 SDO abort codes and their text.
#pragma once

#include <cstdint>

namespace active_yoke {
namespace can {

namespace sdo_abort {
constexpr std::uint32_t kToggleBit = 0x05030000;
constexpr std::uint32_t kTimeout = 0x05040000;
constexpr std::uint32_t kInvalidCommand = 0x05040001;
constexpr std::uint32_t kOutOfMemory = 0x05040005;
constexpr std::uint32_t kUnsupportedAccess = 0x06010000;
constexpr std::uint32_t kWriteOnly = 0x06010001;
constexpr std::uint32_t kReadOnly = 0x06010002;
constexpr std::uint32_t kNoObject = 0x06020000;
constexpr std::uint32_t kLengthMismatch = 0x06070010;
constexpr std::uint32_t kLengthTooHigh = 0x06070012;
constexpr std::uint32_t kLengthTooLow = 0x06070013;
constexpr std::uint32_t kNoSubIndex = 0x06090011;
constexpr std::uint32_t kInvalidValue = 0x06090030;
constexpr std::uint32_t kValueTooHigh = 0x06090031;
constexpr std::uint32_t kValueTooLow = 0x06090032;
constexpr std::uint32_t kGeneral = 0x08000000;
constexpr std::uint32_t kDeviceState = 0x08000022;
}  // namespace sdo_abort

// The CiA 301 text of an abort code ("object does not exist in the object dictionary"); a code outside the
// standard table gives "unknown abort code".
const char* sdoAbortText(std::uint32_t code);

}  // namespace can
}  // namespace active_yoke
