// Who may do what through the bridge. Bound to a loopback address every client may use the controls; bound
// elsewhere a client needs the token (in the WebSocket URL's query, `?token=...`) and without it gets read-only
// views. The controls are an allow-list (parameters, services and client-publish topics by exact name, `*` at
// the end of an entry matches any rest); and whatever the lists say, no client may publish a motor command, a
// safety verdict, a coupling torque or the clock: those names and types are refused here, not configured away.
#pragma once

#include <string>
#include <vector>

namespace active_yoke {
namespace bridge {

// "localhost", 127.0.0.0/8, ::1 (and its IPv4-mapped form ::ffff:127.x.x.x).
bool isLoopbackAddress(const std::string& host);

// The value of `token` in a request resource "/path?a=b&token=XYZ" ("" when absent); %XX decoded.
std::string tokenFromResource(const std::string& resource);

// Comparison whose time does not depend on where the strings differ.
bool tokensEqual(const std::string& a, const std::string& b);

// Topics and types nothing from a client may publish: hw/command, safety/verdict, coupling/torque (any
// namespace), /clock, and the types MotorCommand, SafetyVerdict, CouplingTorque, rosgraph_msgs/Clock.
bool isForbiddenPublication(const std::string& topic, const std::string& type);

// `name` matches `pattern` exactly, or `pattern` ends with '*' and `name` starts with the rest.
bool matchesPattern(const std::string& name, const std::string& pattern);

struct AccessPolicy {
  std::string bind_address = "127.0.0.1";
  std::string token;  // required (non-empty) when bind_address is not loopback
  std::vector<std::string> settable_parameters;  // e.g. "/pilot/controller/Ja", "/coupling/*"
  std::vector<std::string> callable_services;    // e.g. "/pilot/safety/reset"
  std::vector<std::string> publishable_topics;   // client publish; empty = none

  bool tokenRequired() const { return !isLoopbackAddress(bind_address); }
  // Empty when the policy is usable; else why not (a non-local bind without a token, a forbidden topic listed).
  std::string validate() const;
  // Whether a client that connected with request resource `resource` may use the controls.
  bool grantsControl(const std::string& resource) const;

  bool mayPublish(const std::string& topic, const std::string& type) const;
  bool maySetParameter(const std::string& name) const;
  bool mayCallService(const std::string& name) const;
};

}  // namespace bridge
}  // namespace active_yoke
