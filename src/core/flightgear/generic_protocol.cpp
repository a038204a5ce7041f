#include "active_yoke/core/flightgear/generic_protocol.h"

#include <tinyxml2.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace flightgear {

const char* chunkTypeName(ChunkType t) {
  switch (t) {
    case ChunkType::kInt: return "int";
    case ChunkType::kBool: return "bool";
    case ChunkType::kFloat: return "float";
    case ChunkType::kDouble: return "double";
    case ChunkType::kFixed: return "fixed";
    case ChunkType::kString: return "string";
  }
  return "?";
}

int GenericProtocol::indexOf(const std::string& node) const {
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    if (chunks[i].node == node) return static_cast<int>(i);
  }
  return -1;
}

namespace {

std::string unescape(const std::string& in) {
  std::string r;
  const char* s = in.c_str();
  while (*s) {
    if (*s != '\\') { r += *s++; continue; }
    if (!*++s) break;
    switch (*s) {
      case '\\': r += '\\'; break;
      case 'n': r += '\n'; break;
      case 'r': r += '\r'; break;
      case 't': r += '\t'; break;
      case 'v': r += '\v'; break;
      case 'f': r += '\f'; break;
      case 'a': r += '\a'; break;
      case 'b': r += '\b'; break;
      case 'x': {
        if (!*++s) return r;
        int v = 0;
        for (int i = 0; i < 2 && std::isxdigit(static_cast<unsigned char>(*s)); ++i, ++s) {
          v = v * 16 + (std::isdigit(static_cast<unsigned char>(*s)) ? *s - '0'
                                                                     : 10 + std::tolower(*s) - 'a');
        }
        r += static_cast<char>(v);
        continue;
      }
      default:
        if (*s >= '0' && *s <= '7') {
          int v = *s++ - '0';
          for (int i = 0; i < 3 && *s >= '0' && *s <= '7'; ++i, ++s) v = v * 8 + *s - '0';
          r += static_cast<char>(v);
          continue;
        }
        r += *s;
    }
    ++s;
  }
  return r;
}

std::string childText(const tinyxml2::XMLElement* parent, const char* name, const std::string& fallback) {
  const tinyxml2::XMLElement* e = parent->FirstChildElement(name);
  if (!e) return fallback;
  const char* t = e->GetText();
  return t ? std::string(t) : std::string();
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw std::runtime_error("FlightGear protocol " + origin + ": " + what);
}

double number(const tinyxml2::XMLElement* chunk, const char* key, double fallback, const std::string& origin,
              std::size_t index) {
  const std::string text = trim(childText(chunk, key, ""));
  if (text.empty()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v)) {
    fail(origin, "chunk " + std::to_string(index) + ": <" + key + "> '" + text + "' is not a finite number");
  }
  return v;
}

bool truthy(const std::string& text) {
  const std::string t = trim(text);
  return t == "true" || t == "1";
}

// One printf conversion, fitting the type: the format goes straight into snprintf with a value of that type.
void checkFormat(const GenericChunk& c, const std::string& origin, std::size_t index) {
  int conversions = 0;
  char conversion = 0;
  for (std::size_t i = 0; i < c.format.size(); ++i) {
    if (c.format[i] != '%') continue;
    if (i + 1 < c.format.size() && c.format[i + 1] == '%') { ++i; continue; }
    std::size_t j = i + 1;
    while (j < c.format.size() && std::strchr("-+ #0", c.format[j])) ++j;          // flags
    while (j < c.format.size() && std::isdigit(static_cast<unsigned char>(c.format[j]))) ++j;  // width
    if (j < c.format.size() && c.format[j] == '.') {
      ++j;
      while (j < c.format.size() && std::isdigit(static_cast<unsigned char>(c.format[j]))) ++j;
    }
    if (j >= c.format.size()) fail(origin, "chunk " + std::to_string(index) + " (" + c.node +
                                               "): format '" + c.format + "' ends inside a conversion");
    conversion = c.format[j];
    ++conversions;
    i = j;
  }
  const char* allowed = "";
  switch (c.type) {
    case ChunkType::kInt:
    case ChunkType::kBool: allowed = "dixXuoc"; break;
    case ChunkType::kFloat:
    case ChunkType::kDouble:
    case ChunkType::kFixed: allowed = "fFeEgGaA"; break;
    case ChunkType::kString: allowed = "s"; break;
  }
  if (conversions != 1 || !std::strchr(allowed, conversion)) {
    fail(origin, "chunk " + std::to_string(index) + " (" + c.node + "): format '" + c.format +
                     "' must hold exactly one conversion of %[" + allowed + "] for type " + chunkTypeName(c.type));
  }
}

}  // namespace

std::string separatorFromXml(const std::string& text) {
  const std::string s = unescape(text);
  if (s == "newline") return "\n";
  if (s == "tab") return "\t";
  if (s == "space") return " ";
  if (s == "formfeed") return "\f";
  if (s == "carriagereturn") return "\r";
  if (s == "verticaltab") return "\v";
  return s;
}

GenericProtocol parseGenericProtocol(const std::string& xml_text, Direction direction, const std::string& origin) {
  tinyxml2::XMLDocument doc(true, tinyxml2::PRESERVE_WHITESPACE);
  if (doc.Parse(xml_text.c_str(), xml_text.size()) != tinyxml2::XML_SUCCESS) {
    fail(origin, std::string("not well-formed XML: ") + (doc.ErrorStr() ? doc.ErrorStr() : "?"));
  }
  const tinyxml2::XMLElement* root = doc.FirstChildElement("PropertyList");
  if (!root) fail(origin, "no <PropertyList> root element");
  const tinyxml2::XMLElement* generic = root->FirstChildElement("generic");
  const char* block_name = direction == Direction::kOutput ? "output" : "input";
  const tinyxml2::XMLElement* block = generic ? generic->FirstChildElement(block_name) : nullptr;
  if (!block) fail(origin, std::string("no <generic><") + block_name + "> block");

  GenericProtocol p;
  p.direction = direction;
  p.origin = origin;
  if (truthy(childText(block, "binary_mode", "false"))) {
    fail(origin, "binary_mode true is not supported by the bridge: use the ASCII mode (binary_mode false)");
  }
  p.var_separator = separatorFromXml(childText(block, "var_separator", ""));
  p.line_separator = separatorFromXml(childText(block, "line_separator", ""));
  // FlightGear appends a newline to an input protocol's line separator (generic.cxx, reinit).
  if (direction == Direction::kInput && (p.line_separator.empty() || p.line_separator.back() != '\n')) {
    p.line_separator.push_back('\n');
  }

  std::size_t index = 0;
  for (const tinyxml2::XMLElement* e = block->FirstChildElement("chunk"); e;
       e = e->NextSiblingElement("chunk"), ++index) {
    GenericChunk c;
    c.name = trim(childText(e, "name", ""));
    c.node = trim(childText(e, "node", "/null"));
    const std::string type = trim(childText(e, "type", ""));
    if (type == "bool" || type == "boolean") c.type = ChunkType::kBool;
    else if (type == "float") c.type = ChunkType::kFloat;
    else if (type == "double") c.type = ChunkType::kDouble;
    else if (type == "fixed") c.type = ChunkType::kFixed;
    else if (type == "string") c.type = ChunkType::kString;
    else if (type == "int" || type == "integer" || type.empty()) c.type = ChunkType::kInt;
    else fail(origin, "chunk " + std::to_string(index) + " (" + c.node + "): unknown <type> '" + type +
                          "' (int, bool, float, double, fixed, string)");
    c.format = unescape(childText(e, "format", "%d"));
    c.factor = number(e, "factor", 1.0, origin, index);
    c.offset = number(e, "offset", 0.0, origin, index);
    if (c.factor == 0.0) fail(origin, "chunk " + std::to_string(index) + " (" + c.node + "): <factor> 0");
    checkFormat(c, origin, index);
    p.chunks.push_back(c);
  }
  if (p.chunks.empty()) fail(origin, "no <chunk> in the block");
  if (p.chunks.size() > 1 && p.var_separator.empty()) fail(origin, "several chunks but no <var_separator>");
  if (p.line_separator.empty()) fail(origin, "no <line_separator>");
  return p;
}

GenericProtocol loadGenericProtocol(const std::string& path, Direction direction) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("FlightGear protocol " + path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseGenericProtocol(ss.str(), direction, path);
}

}  // namespace flightgear
}  // namespace active_yoke
