// The can-utils candump notation, the lingua franca of CAN logs and scripted tests:
//   compact   601#2F60600A00000000     (3 hex digits: 11-bit id; 8: 29-bit id, or an error frame when
//                                       CAN_ERR_FLAG 0x20000000 is set; "R" or "R<dlc>" for a remote frame)
//   log (-L)  (1765000000.000123) can0 181#0A00F4010000
// Formatting writes into a caller's buffer (no allocation, usable on a logging thread at bus rate); parsing
// is for tools and tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "active_yoke/core/can/can_frame.h"

namespace active_yoke {
namespace can {

// Longest compact form: 8 id digits + '#' + 16 data digits + NUL.
constexpr std::size_t kCandumpFrameChars = 26;
// Longest log line without the interface name: "(" 20 digits "." 6 digits ") " + frame + NUL.
constexpr std::size_t kCandumpLogChars = 32 + kCandumpFrameChars;

// Compact form into buf; returns its length, 0 if `size` is too small (buf then empty if size > 0).
std::size_t formatCandumpFrame(const CanFrame& frame, char* buf, std::size_t size);
// "(sec.usec) iface frame" into buf; timestamp [us since the Unix epoch]; returns the length, 0 if too small.
std::size_t formatCandumpLog(const CanFrame& frame, std::int64_t timestamp_us, const char* iface, char* buf,
                             std::size_t size);
std::string toCandump(const CanFrame& frame);

// Parses the compact form. On failure returns false and, if `error` is given, says what is wrong.
bool parseCandumpFrame(const std::string& text, CanFrame& frame, std::string* error = nullptr);

struct CandumpRecord {
  std::int64_t timestamp_us = 0;  // [us since the Unix epoch]
  std::string iface;
  CanFrame frame{};
};
// Parses one `candump -L` line (a trailing " R"/" T" direction flag, as some tools write, is accepted).
bool parseCandumpLog(const std::string& line, CandumpRecord& record, std::string* error = nullptr);

// Throwing forms for tests and scripts: std::invalid_argument quoting the text and the expected form.
CanFrame candumpFrame(const std::string& text);

}  // namespace can
}  // namespace active_yoke
