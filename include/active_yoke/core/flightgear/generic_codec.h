// One ASCII datagram of a generic protocol, read and written in terms of the property values, as each end of the
// link does it (FlightGear 2020.3 src/Network/generic.cxx):
//   <output> (FlightGear sends):  wire = offset + property * factor;  the bridge reads property = (wire - offset) / factor
//   <input>  (FlightGear reads):  property = offset + wire * factor;  the bridge writes wire = (property - offset) / factor
// writeDatagram() is the sender's side of the protocol's direction, readDatagram() the receiver's, so a test's fake
// FlightGear and the bridge use the same two functions on the same file. A value is formatted with the chunk's own
// printf format, passed as FlightGear passes it (int for int and bool, float for float and fixed, double for
// double). Strings are carried as nothing (NaN) on read and refused on write.
//
// The reader is strict where FlightGear is lax (atoi/strtod of whatever is there): a datagram must have exactly one
// field per chunk, end with the line separator, and every field must be a finite number; anything else is a
// malformed datagram, reported as such so that the bridge counts and ignores it. No allocation: the caller owns
// the buffers.
#pragma once

#include <cstddef>

#include "active_yoke/core/flightgear/generic_protocol.h"

namespace active_yoke {
namespace flightgear {

enum class DatagramError {
  kNone,
  kNoLineSeparator,  // the datagram does not end with the protocol's line separator
  kFieldCount,       // fewer or more fields than chunks
  kNotANumber,       // a field that does not parse as a whole number (int/bool) or real (float/double/fixed)
  kNonFinite,        // nan, inf
  kTooLong,          // longer than the reader's buffer
};
const char* datagramErrorText(DatagramError e);

struct ReadResult {
  DatagramError error = DatagramError::kNone;
  int field = -1;  // the offending chunk index, or -1
  bool ok() const { return error == DatagramError::kNone; }
};

// values[i] receives chunk i's property value (NaN for strings); n must be >= p.chunks.size().
// On error the values already written are unspecified: use them only when ok().
ReadResult readDatagram(const GenericProtocol& p, const char* data, std::size_t length, double* values,
                        std::size_t n);

// Writes the datagram into buf (NUL-terminated); returns its length without the NUL, or -1 when it does not fit or
// a value is non-finite (nothing is to be sent then). n must be p.chunks.size().
int writeDatagram(const GenericProtocol& p, const double* values, std::size_t n, char* buf, std::size_t capacity);

}  // namespace flightgear
}  // namespace active_yoke
