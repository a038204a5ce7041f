// One row of the fault campaign (issue 18, docs/safety.md "Fault campaign"): what a campaign test measured for
// one fault. The test asserts the bound itself (EXPECT_LE in the test, so the test fails when a row exceeds it);
// writeCampaignRow() also writes the row as <id>.<backend>.<layout>.json into $AY_FAULT_CAMPAIGN_DIR when that is
// set (scripts/test.sh sets it; scripts/fault_campaign.py makes the table from the files). ROS-free: the gtests
// of the core include it too.
#pragma once

#include <sys/stat.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

namespace active_yoke {
namespace campaign {

struct Row {
  std::string id;           // short, stable, [a-z0-9_]
  std::string fault;        // what went wrong, in a bench user's words
  std::string backend;      // "sim" | "can"
  std::string layout;       // "one_process" | "per_yoke" | "core"
  std::string injected;     // where the fault was injected
  std::string detected_by;  // the class / check that saw it
  std::optional<std::int64_t> cycles_to_zero_torque;  // measured at the drive; nothing: torque never on
  std::int64_t bound_cycles = 0;
  bool deterministic = true;  // lockstep or explicit time
  bool latched = false;       // torque stays off until an operator action
  std::string recovery;       // what brings the yoke back (the test does it)
  std::string test;           // "rostest campaign_x.test (Fixture.Case)" or "gtest Fixture.Case"
};

inline std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

inline std::string toJson(const Row& r) {
  const std::string measured =
      r.cycles_to_zero_torque ? std::to_string(*r.cycles_to_zero_torque) : std::string("null");
  return "{\"id\": " + jsonString(r.id) + ",\n \"fault\": " + jsonString(r.fault) +
         ",\n \"backend\": " + jsonString(r.backend) + ",\n \"layout\": " + jsonString(r.layout) +
         ",\n \"injected\": " + jsonString(r.injected) + ",\n \"detected_by\": " + jsonString(r.detected_by) +
         ",\n \"cycles_to_zero_torque\": " + measured + ",\n \"bound_cycles\": " + std::to_string(r.bound_cycles) +
         ",\n \"deterministic\": " + (r.deterministic ? "true" : "false") +
         ",\n \"latched\": " + (r.latched ? "true" : "false") + ",\n \"recovery\": " + jsonString(r.recovery) +
         ",\n \"test\": " + jsonString(r.test) + "}\n";
}

// Writes the row when $AY_FAULT_CAMPAIGN_DIR is set (the directory is created if its parent exists);
// returns an error text, empty when written or not asked for.
inline std::string writeCampaignRow(const Row& r) {
  const char* dir = std::getenv("AY_FAULT_CAMPAIGN_DIR");
  if (!dir || !*dir) return "";
  const std::string d(dir);
  if (::mkdir(d.c_str(), 0755) != 0 && errno != EEXIST) return "cannot create " + d;
  const std::string path = d + "/" + r.id + "." + r.backend + "." + r.layout + ".json";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return "cannot write " + path;
  const std::string text = toJson(r);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  return (std::fclose(f) == 0 && ok) ? "" : "cannot write " + path;
}

}  // namespace campaign
}  // namespace active_yoke
