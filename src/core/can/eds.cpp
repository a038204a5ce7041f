#include "active_yoke/core/can/eds.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace can {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
bool hexNumber(const std::string& s, unsigned long max, unsigned long& out) {
  if (s.empty() || s.size() > 8) return false;
  for (char c : s)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  out = std::stoul(s, nullptr, 16);
  return out <= max;
}
// "0x0007", "7" (CiA 306 writes numbers in C notation: 0x hex, 0 octal, else decimal).
bool number(const std::string& s, unsigned long& out) {
  try {
    std::size_t used = 0;
    out = std::stoul(s, &used, 0);
    return used == s.size();
  } catch (const std::exception&) {
    return false;
  }
}
std::string object(std::uint16_t index, std::uint8_t sub) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X:%02X", index, sub);
  return buf;
}
bool readable(const std::string& a) { return a == "ro" || a == "rw" || a == "rwr" || a == "rww" || a == "const"; }
bool writable(const std::string& a) { return a == "wo" || a == "rw" || a == "rwr" || a == "rww"; }

}  // namespace

unsigned edsDataTypeSize(std::uint16_t t) {
  switch (t) {
    case 0x0001: case 0x0002: case 0x0005: return 1;  // BOOLEAN, INTEGER8, UNSIGNED8
    case 0x0003: case 0x0006: return 2;               // INTEGER16, UNSIGNED16
    case 0x0004: case 0x0007: return 4;               // INTEGER32, UNSIGNED32
    default: return 0;
  }
}

bool cia402ObjectOfPdoKey(const std::string& key, std::uint16_t& index) {
  static const std::pair<const char*, std::uint16_t> table[] = {
      {"controlword", 0x6040},     {"statusword", 0x6041},     {"mode_display", 0x6061},
      {"position_actual", 0x6064}, {"velocity_actual", 0x606C}, {"target_torque", 0x6071},
      {"torque_actual", 0x6077},   {"current_actual", 0x6078}};
  for (const auto& e : table)
    if (key == e.first) {
      index = e.second;
      return true;
    }
  return false;
}

Eds Eds::parse(const std::string& text, const std::string& source) {
  Eds eds;
  eds.source_ = source;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool in_object = false;
  std::pair<std::uint16_t, std::uint8_t> key{0, 0};
  EdsEntry entry;
  bool has_type = false;
  auto flush = [&] {
    if (in_object && has_type) eds.entries_[key] = entry;
  };
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(source + " line " + std::to_string(n) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++n;
    const std::string t = trim(line);
    if (t.empty() || t[0] == ';' || t[0] == '#') continue;
    if (t.front() == '[') {
      if (t.back() != ']') fail("section '" + t + "' without its closing ']'");
      flush();
      const std::string name = lower(t.substr(1, t.size() - 2));
      unsigned long idx = 0, sub = 0;
      const auto s = name.find("sub");
      in_object = s == std::string::npos ? hexNumber(name, 0xFFFF, idx)
                                         : hexNumber(name.substr(0, s), 0xFFFF, idx) && hexNumber(name.substr(s + 3), 0xFF, sub);
      key = {static_cast<std::uint16_t>(idx), static_cast<std::uint8_t>(sub)};
      entry = EdsEntry{};
      has_type = false;
      continue;
    }
    const auto eq = t.find('=');
    if (eq == std::string::npos) fail("'" + t + "' is neither a [section] nor key=value");
    if (!in_object) continue;
    const std::string k = lower(trim(t.substr(0, eq)));
    const std::string v = trim(t.substr(eq + 1));
    if (k == "datatype") {
      unsigned long dt = 0;
      if (!number(v, dt) || dt > 0xFFFF) fail("DataType = '" + v + "': expected a number 0x0001..0xFFFF");
      entry.data_type = static_cast<std::uint16_t>(dt);
      has_type = true;  // objects with sub-indices (RECORD, ARRAY) have none: their subs are the entries
    } else if (k == "accesstype") {
      entry.access = lower(v);
      if (!readable(entry.access) && !writable(entry.access))
        fail("AccessType = '" + v + "': allowed ro, wo, rw, rwr, rww, const");
    } else if (k == "parametername") {
      entry.name = v;
    } else if (k == "defaultvalue") {
      entry.default_value = v;
    }
  }
  flush();
  return eds;
}

Eds Eds::load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("eds_file = '" + path + "': cannot open the file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse(ss.str(), path);
}

bool Eds::defaultValue(std::uint16_t index, std::uint8_t sub, std::uint32_t& out) const {
  const EdsEntry* e = find(index, sub);
  unsigned long v = 0;
  if (!e || e->default_value.empty() || !number(e->default_value, v) || v > 0xFFFFFFFFul) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

const EdsEntry* Eds::find(std::uint16_t index, std::uint8_t sub) const {
  const auto it = entries_.find({index, sub});
  return it == entries_.end() ? nullptr : &it->second;
}

std::vector<std::string> checkAgainstEds(const Eds& eds, std::uint8_t node_id, const std::vector<SdoWrite>& writes,
                                         const std::vector<PdoConfig>& tpdos, const std::vector<PdoConfig>& rpdos) {
  std::vector<std::string> problems;
  const std::string node = "node " + std::to_string(node_id) + " ";
  auto check = [&](std::uint16_t index, std::uint8_t sub, unsigned size, bool write, const std::string& what) {
    const std::string where = node + object(index, sub) + " (" + what + ")";
    const EdsEntry* e = eds.find(index, sub);
    if (!e) {
      problems.push_back(where + ": not in " + eds.source());
      return;
    }
    const unsigned eds_size = edsDataTypeSize(e->data_type);
    char type[8];
    std::snprintf(type, sizeof type, "0x%04X", e->data_type);
    if (eds_size != size)
      problems.push_back(where + ": " + std::to_string(size) + " bytes configured, but DataType " + type +
                         (eds_size ? " has " + std::to_string(eds_size) + " bytes" : " is not a basic integer type") +
                         " in " + eds.source());
    if (write ? !writable(e->access) : !readable(e->access))
      problems.push_back(where + ": AccessType " + e->access + " in " + eds.source() + ", but it is " +
                         (write ? "written (allowed: rw, wo, rww, rwr)" : "read (allowed: ro, rw, rwr, rww, const)"));
  };
  for (const SdoWrite& w : writes) check(w.index, w.sub_index, w.size, true, w.what.empty() ? "start-up write" : w.what);
  auto mapped = [&](const std::vector<PdoConfig>& pdos, bool write) {
    for (const PdoConfig& p : pdos)
      for (const PdoFieldConfig& f : p.fields) {
        std::uint16_t index = 0;
        unsigned len = 0;
        bool is_signed = false;
        if (!cia402ObjectOfPdoKey(f.key, index) || !pdoTypeInfo(f.type, len, is_signed)) continue;
        check(index, 0, len, write, f.key + " in " + (p.name.empty() ? std::string("a PDO") : p.name));
      }
  };
  mapped(tpdos, false);
  mapped(rpdos, true);
  return problems;
}

}  // namespace can
}  // namespace active_yoke
