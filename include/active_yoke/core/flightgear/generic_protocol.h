// A FlightGear generic-protocol file ($FG_ROOT/Protocol/<name>.xml, FlightGear's docs-mini/README.protocol):
// which properties one datagram carries, in which order, with which type, printf format, factor and offset.
// The bridge reads the very file it gives FlightGear, so what it parses and formats cannot drift from what
// FlightGear sends and expects.
//
// Read as FlightGear 2020.3 reads it (src/Network/generic.cxx): a chunk's type defaults to int, its format to
// "%d", its factor to 1 and its offset to 0; "bool"/"boolean", "float", "double", "fixed", "string" otherwise;
// the separators may be escaped text or the words newline, tab, space, formfeed, carriagereturn, verticaltab;
// an input protocol's line separator gets a '\n' appended when it does not end in one. Stricter than FlightGear
// where a mistake would be silent: only ASCII mode (binary_mode true is refused), and each format must hold exactly
// one conversion that fits the chunk's type (a "%s" for a float would be undefined behaviour in snprintf).
#pragma once

#include <string>
#include <vector>

namespace active_yoke {
namespace flightgear {

enum class ChunkType { kInt, kBool, kFloat, kDouble, kFixed, kString };
const char* chunkTypeName(ChunkType t);

struct GenericChunk {
  std::string name;  // <name>: documentation only
  std::string node;  // <node>: the property path ("/null" when absent, as FlightGear)
  ChunkType type = ChunkType::kInt;
  std::string format = "%d";
  double factor = 1.0;
  double offset = 0.0;
};

// As FlightGear names the direction: an <output> block is what FlightGear sends, an <input> what it reads.
enum class Direction { kOutput, kInput };

struct GenericProtocol {
  Direction direction = Direction::kOutput;
  std::string var_separator = "";
  std::string line_separator = "";
  std::vector<GenericChunk> chunks;
  std::string origin;  // file name, for messages

  // Index of the chunk carrying this property, -1 if none.
  int indexOf(const std::string& node) const;
};

// Throws std::runtime_error naming the origin, the chunk and what is wrong.
GenericProtocol parseGenericProtocol(const std::string& xml_text, Direction direction, const std::string& origin);
GenericProtocol loadGenericProtocol(const std::string& path, Direction direction);

// FlightGear's fgUnescape (\n \t \r \f \v \\ \" \' \a \b \e, \xHH, \NNN octal) then its separator words.
std::string separatorFromXml(const std::string& text);

}  // namespace flightgear
}  // namespace active_yoke
