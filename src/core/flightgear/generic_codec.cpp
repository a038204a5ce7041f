#include "active_yoke/core/flightgear/generic_codec.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace active_yoke {
namespace flightgear {

const char* datagramErrorText(DatagramError e) {
  switch (e) {
    case DatagramError::kNone: return "ok";
    case DatagramError::kNoLineSeparator: return "does not end with the line separator";
    case DatagramError::kFieldCount: return "wrong number of fields";
    case DatagramError::kNotANumber: return "a field is not a number";
    case DatagramError::kNonFinite: return "a field is not finite";
    case DatagramError::kTooLong: return "too long";
  }
  return "?";
}

namespace {

constexpr std::size_t kMaxDatagram = 2048;  // FlightGear's FG_MAX_MSG_SIZE is 16384; ours are < 200 bytes

bool isInteger(ChunkType t) { return t == ChunkType::kInt || t == ChunkType::kBool; }

// The property value the receiver gets from a wire value.
// A bool has neither factor nor offset in FlightGear (generic.cxx): 0 or 1 on the wire.
double toProperty(const GenericProtocol& p, const GenericChunk& c, double wire) {
  if (c.type == ChunkType::kBool) return wire != 0.0 ? 1.0 : 0.0;
  if (p.direction == Direction::kOutput) return (wire - c.offset) / c.factor;  // the bridge undoes FlightGear
  return c.offset + wire * c.factor;                                          // FlightGear's own reading
}

// The wire value the sender writes for a property value.
double toWire(const GenericProtocol& p, const GenericChunk& c, double property) {
  if (c.type == ChunkType::kBool) return property != 0.0 ? 1.0 : 0.0;
  if (p.direction == Direction::kOutput) return c.offset + property * c.factor;  // FlightGear's own writing
  return (property - c.offset) / c.factor;                                      // so that FlightGear reads property
}

}  // namespace

ReadResult readDatagram(const GenericProtocol& p, const char* data, std::size_t length, double* values,
                        std::size_t n) {
  ReadResult r;
  if (length >= kMaxDatagram) { r.error = DatagramError::kTooLong; return r; }
  const std::string& line_sep = p.line_separator;
  if (length < line_sep.size() || std::memcmp(data + length - line_sep.size(), line_sep.data(), line_sep.size()) != 0) {
    r.error = DatagramError::kNoLineSeparator;
    return r;
  }
  char buf[kMaxDatagram];
  const std::size_t body = length - line_sep.size();
  std::memcpy(buf, data, body);
  buf[body] = '\0';
  if (std::memchr(buf, '\0', body) != nullptr) { r.error = DatagramError::kNotANumber; return r; }

  const std::string& sep = p.var_separator;
  char* field = buf;
  const std::size_t chunks = p.chunks.size();
  if (n < chunks) { r.error = DatagramError::kFieldCount; return r; }
  for (std::size_t i = 0; i < chunks; ++i) {
    char* next = nullptr;
    if (i + 1 < chunks) {
      char* at = std::strstr(field, sep.c_str());
      if (!at) { r.error = DatagramError::kFieldCount; r.field = static_cast<int>(i); return r; }
      *at = '\0';
      next = at + sep.size();
    } else if (!sep.empty() && std::strstr(field, sep.c_str()) != nullptr) {
      r.error = DatagramError::kFieldCount;
      r.field = static_cast<int>(i);
      return r;
    }
    const GenericChunk& c = p.chunks[i];
    if (c.type == ChunkType::kString) {
      values[i] = std::numeric_limits<double>::quiet_NaN();
    } else {
      char* end = nullptr;
      errno = 0;
      double wire = 0.0;
      if (isInteger(c.type)) {
        const long v = std::strtol(field, &end, 10);
        wire = static_cast<double>(v);
      } else {
        wire = std::strtod(field, &end);
      }
      if (end == field || *end != '\0' || errno == ERANGE) {
        // strtod takes "nan" and "inf": a non-finite value is told apart from text that is no number at all.
        r.error = (end != field && *end == '\0') ? DatagramError::kNonFinite : DatagramError::kNotANumber;
        r.field = static_cast<int>(i);
        return r;
      }
      if (!std::isfinite(wire)) { r.error = DatagramError::kNonFinite; r.field = static_cast<int>(i); return r; }
      values[i] = toProperty(p, c, wire);
    }
    field = next;
  }
  return r;
}

int writeDatagram(const GenericProtocol& p, const double* values, std::size_t n, char* buf, std::size_t capacity) {
  if (n != p.chunks.size() || capacity == 0) return -1;
  std::size_t len = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const GenericChunk& c = p.chunks[i];
    if (c.type == ChunkType::kString || !std::isfinite(values[i])) return -1;
    if (i > 0) {
      if (len + p.var_separator.size() >= capacity) return -1;
      std::memcpy(buf + len, p.var_separator.data(), p.var_separator.size());
      len += p.var_separator.size();
    }
    const double wire = toWire(p, c, values[i]);
    int w = 0;
    switch (c.type) {
      case ChunkType::kInt: w = std::snprintf(buf + len, capacity - len, c.format.c_str(), static_cast<int>(wire)); break;
      case ChunkType::kBool: w = std::snprintf(buf + len, capacity - len, c.format.c_str(), wire != 0.0 ? 1 : 0); break;
      case ChunkType::kFloat:
      case ChunkType::kFixed:
        w = std::snprintf(buf + len, capacity - len, c.format.c_str(), static_cast<double>(static_cast<float>(wire)));
        break;
      case ChunkType::kDouble: w = std::snprintf(buf + len, capacity - len, c.format.c_str(), wire); break;
      case ChunkType::kString: return -1;
    }
    if (w < 0 || len + static_cast<std::size_t>(w) >= capacity) return -1;
    len += static_cast<std::size_t>(w);
  }
  if (len + p.line_separator.size() >= capacity) return -1;
  std::memcpy(buf + len, p.line_separator.data(), p.line_separator.size());
  len += p.line_separator.size();
  buf[len] = '\0';
  return static_cast<int>(len);
}

}  // namespace flightgear
}  // namespace active_yoke
