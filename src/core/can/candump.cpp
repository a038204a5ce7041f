#include "active_yoke/core/can/candump.h"

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace active_yoke {
namespace can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool fail(std::string* error, const std::string& text, const char* why) {
  if (error != nullptr) {
    *error = "candump frame '" + text + "': " + why +
             " (expected <3 hex id>#<0-8 data bytes in hex>, <8 hex id>#..., or <id>#R[dlc])";
  }
  return false;
}

}  // namespace

std::size_t formatCandumpFrame(const CanFrame& frame, char* buf, std::size_t size) {
  char tmp[kCandumpFrameChars];
  std::size_t n = 0;
  std::uint32_t id;
  int digits;
  if (isErrorFrame(frame)) {
    id = frame.can_id & (CAN_ERR_MASK | CAN_ERR_FLAG);
    digits = 8;
  } else if (isExtended(frame)) {
    id = frame.can_id & CAN_EFF_MASK;
    digits = 8;
  } else {
    id = frame.can_id & CAN_SFF_MASK;
    digits = 3;
  }
  for (int i = digits - 1; i >= 0; --i) tmp[n++] = kHex[(id >> (4 * i)) & 0xF];
  tmp[n++] = '#';
  const std::uint8_t len = frame.len > 8 ? 8 : frame.len;
  if (isRemote(frame)) {
    tmp[n++] = 'R';
    if (len > 0) tmp[n++] = kHex[len];
  } else {
    for (std::uint8_t i = 0; i < len; ++i) {
      tmp[n++] = kHex[frame.data[i] >> 4];
      tmp[n++] = kHex[frame.data[i] & 0xF];
    }
  }
  tmp[n] = '\0';
  if (n + 1 > size) {
    if (size > 0) buf[0] = '\0';
    return 0;
  }
  std::memcpy(buf, tmp, n + 1);
  return n;
}

std::size_t formatCandumpLog(const CanFrame& frame, std::int64_t timestamp_us, const char* iface, char* buf,
                             std::size_t size) {
  char f[kCandumpFrameChars];
  formatCandumpFrame(frame, f, sizeof f);
  const std::int64_t sec = timestamp_us / 1000000;
  const std::int64_t usec = timestamp_us % 1000000;
  const int n = std::snprintf(buf, size, "(%" PRId64 ".%06" PRId64 ") %s %s", sec, usec, iface, f);
  if (n < 0 || static_cast<std::size_t>(n) >= size) {
    if (size > 0) buf[0] = '\0';
    return 0;
  }
  return static_cast<std::size_t>(n);
}

std::string toCandump(const CanFrame& frame) {
  char buf[kCandumpFrameChars];
  formatCandumpFrame(frame, buf, sizeof buf);
  return buf;
}

bool parseCandumpFrame(const std::string& text, CanFrame& frame, std::string* error) {
  std::memset(&frame, 0, sizeof frame);
  const std::size_t hash = text.find('#');
  if (hash == std::string::npos) return fail(error, text, "no '#'");
  if (hash != 3 && hash != 8) return fail(error, text, "the id must have 3 or 8 hex digits");
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = hexValue(text[i]);
    if (v < 0) return fail(error, text, "the id is not hexadecimal");
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  if (hash == 3) {
    if (id > CAN_SFF_MASK) return fail(error, text, "an 11-bit id is at most 7FF");
    frame.can_id = id;
  } else if (id & CAN_ERR_FLAG) {
    frame.can_id = id & (CAN_ERR_FLAG | CAN_ERR_MASK);
  } else {
    frame.can_id = (id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  }
  std::size_t pos = hash + 1;
  if (pos < text.size() && (text[pos] == 'R' || text[pos] == 'r')) {
    frame.can_id |= CAN_RTR_FLAG;
    if (pos + 1 < text.size()) {
      const int v = hexValue(text[pos + 1]);
      if (v < 0 || v > 8 || pos + 2 != text.size()) return fail(error, text, "a remote frame's DLC is 0..8");
      frame.len = static_cast<std::uint8_t>(v);
    }
    return true;
  }
  std::uint8_t n = 0;
  while (pos < text.size()) {
    if (text[pos] == '.') {  // can-utils allows '.' between bytes
      ++pos;
      continue;
    }
    if (pos + 1 >= text.size()) return fail(error, text, "odd number of data digits");
    const int hi = hexValue(text[pos]);
    const int lo = hexValue(text[pos + 1]);
    if (hi < 0 || lo < 0) return fail(error, text, "data is not hexadecimal");
    if (n == 8) return fail(error, text, "more than 8 data bytes");
    frame.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    pos += 2;
  }
  frame.len = n;
  return true;
}

bool parseCandumpLog(const std::string& line, CandumpRecord& record, std::string* error) {
  auto bad = [&](const char* why) {
    if (error != nullptr) *error = "candump -L line '" + line + "': " + why + " (expected '(sec.usec) iface frame')";
    return false;
  };
  std::size_t p = line.find_first_not_of(" \t");
  if (p == std::string::npos || line[p] != '(') return bad("no '(' timestamp");
  const std::size_t close = line.find(')', p);
  if (close == std::string::npos) return bad("no ')'");
  const std::string stamp = line.substr(p + 1, close - p - 1);
  const std::size_t dot = stamp.find('.');
  if (dot == std::string::npos || dot == 0 || stamp.size() - dot - 1 != 6) {
    return bad("the timestamp must be seconds.microseconds (6 digits)");
  }
  std::int64_t sec = 0, usec = 0;
  for (std::size_t i = 0; i < stamp.size(); ++i) {
    if (i == dot) continue;
    if (stamp[i] < '0' || stamp[i] > '9') return bad("the timestamp is not decimal");
    std::int64_t& t = i < dot ? sec : usec;
    t = t * 10 + (stamp[i] - '0');
  }
  record.timestamp_us = sec * 1000000 + usec;
  const std::size_t i0 = line.find_first_not_of(' ', close + 1);
  if (i0 == std::string::npos) return bad("no interface");
  const std::size_t i1 = line.find(' ', i0);
  if (i1 == std::string::npos) return bad("no frame");
  record.iface = line.substr(i0, i1 - i0);
  const std::size_t f0 = line.find_first_not_of(' ', i1);
  if (f0 == std::string::npos) return bad("no frame");
  std::size_t f1 = line.find_first_of(" \t\r\n", f0);
  const std::string frame = line.substr(f0, f1 == std::string::npos ? std::string::npos : f1 - f0);
  if (f1 != std::string::npos) {
    const std::size_t rest = line.find_first_not_of(" \t\r\n", f1);
    if (rest != std::string::npos) {
      const std::string flag = line.substr(rest);
      if (flag.find_first_not_of(" \t\r\n", 1) != std::string::npos ||
          (flag[0] != 'R' && flag[0] != 'T')) {
        return bad("unexpected text after the frame");
      }
    }
  }
  return parseCandumpFrame(frame, record.frame, error);
}

CanFrame candumpFrame(const std::string& text) {
  CanFrame f;
  std::string error;
  if (!parseCandumpFrame(text, f, &error)) throw std::invalid_argument(error);
  return f;
}

}  // namespace can
}  // namespace active_yoke
