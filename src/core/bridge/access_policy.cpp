// Access policy of the bridge: see include/active_yoke/core/bridge/access_policy.h.
#include "active_yoke/core/bridge/access_policy.h"

#include <algorithm>
#include <cctype>

namespace active_yoke {
namespace bridge {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// "/a/b/hw/command" and "hw/command" end with the name; "/a/xhw/command" does not.
bool endsWithName(const std::string& topic, const std::string& name) {
  if (topic == name || topic == "/" + name) return true;
  return endsWith(topic, "/" + name);
}

bool isDottedQuadLoopback(const std::string& host) {
  // 127.x.x.x with four decimal parts each 0..255.
  int parts = 0;
  std::size_t i = 0;
  int first = -1;
  while (i <= host.size()) {
    std::size_t j = host.find('.', i);
    if (j == std::string::npos) j = host.size();
    const std::string part = host.substr(i, j - i);
    if (part.empty() || part.size() > 3 || !std::all_of(part.begin(), part.end(), ::isdigit)) return false;
    const int v = std::stoi(part);
    if (v > 255) return false;
    if (parts == 0) first = v;
    ++parts;
    i = j + 1;
    if (j == host.size()) break;
  }
  return parts == 4 && first == 127;
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percentDecode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      const int hi = hexValue(s[i + 1]), lo = hexValue(s[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out.push_back(static_cast<char>(hi * 16 + lo));
        i += 2;
        continue;
      }
    }
    out.push_back(s[i] == '+' ? ' ' : s[i]);
  }
  return out;
}

}  // namespace

bool isLoopbackAddress(const std::string& host_in) {
  std::string host = host_in;
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  std::transform(host.begin(), host.end(), host.begin(), ::tolower);
  if (host == "localhost" || host == "::1" || host == "0:0:0:0:0:0:0:1") return true;
  const std::string mapped = "::ffff:";
  if (host.compare(0, mapped.size(), mapped) == 0) host = host.substr(mapped.size());
  return isDottedQuadLoopback(host);
}

std::string tokenFromResource(const std::string& resource) {
  const std::size_t q = resource.find('?');
  if (q == std::string::npos) return "";
  std::string query = resource.substr(q + 1);
  const std::size_t hash = query.find('#');
  if (hash != std::string::npos) query.resize(hash);
  std::size_t i = 0;
  while (i <= query.size()) {
    std::size_t j = query.find('&', i);
    if (j == std::string::npos) j = query.size();
    const std::string pair = query.substr(i, j - i);
    const std::size_t eq = pair.find('=');
    if (eq != std::string::npos && pair.substr(0, eq) == "token") return percentDecode(pair.substr(eq + 1));
    i = j + 1;
  }
  return "";
}

bool tokensEqual(const std::string& a, const std::string& b) {
  unsigned diff = static_cast<unsigned>(a.size() ^ b.size());
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned>(x ^ y);
  }
  return diff == 0;
}

bool isForbiddenPublication(const std::string& topic, const std::string& type) {
  for (const char* name : {"hw/command", "safety/verdict", "coupling/torque", "clock"}) {
    if (std::string(name) == "clock" ? (topic == "/clock" || topic == "clock") : endsWithName(topic, name)) {
      return true;
    }
  }
  for (const char* t : {"active_yoke/MotorCommand", "active_yoke/SafetyVerdict", "active_yoke/CouplingTorque",
                        "rosgraph_msgs/Clock"}) {
    if (type == t) return true;
  }
  return false;
}

bool matchesPattern(const std::string& name, const std::string& pattern) {
  if (!pattern.empty() && pattern.back() == '*') {
    return name.compare(0, pattern.size() - 1, pattern, 0, pattern.size() - 1) == 0;
  }
  return name == pattern;
}

namespace {
bool anyMatch(const std::string& name, const std::vector<std::string>& patterns) {
  return std::any_of(patterns.begin(), patterns.end(),
                     [&](const std::string& p) { return matchesPattern(name, p); });
}
}  // namespace

std::string AccessPolicy::validate() const {
  if (tokenRequired() && token.empty()) {
    return "bind address '" + bind_address +
           "' is not a loopback address: a token is required for control (give one, or bind to 127.0.0.1)";
  }
  for (const std::string& t : publishable_topics) {
    if (isForbiddenPublication(t, "") || t.find('*') != std::string::npos) {
      return "publishable topic '" + t +
             "' refused: no client may publish hw/command, safety/verdict, coupling/torque or /clock (and "
             "publishable topics are exact names)";
    }
  }
  return "";
}

bool AccessPolicy::grantsControl(const std::string& resource) const {
  if (!tokenRequired()) return true;
  if (token.empty()) return false;
  return tokensEqual(tokenFromResource(resource), token);
}

bool AccessPolicy::mayPublish(const std::string& topic, const std::string& type) const {
  if (isForbiddenPublication(topic, type)) return false;
  return std::find(publishable_topics.begin(), publishable_topics.end(), topic) != publishable_topics.end();
}

bool AccessPolicy::maySetParameter(const std::string& name) const { return anyMatch(name, settable_parameters); }

bool AccessPolicy::mayCallService(const std::string& name) const { return anyMatch(name, callable_services); }

}  // namespace bridge
}  // namespace active_yoke
