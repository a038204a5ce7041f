// Who may speak on a safety-relevant topic (hw/command, safety/verdict). The publisher name that ROS reports is
// the node's: with nodelets that is the manager, shared by every nodelet in it, so a second monitor loaded into
// the yoke's manager for debugging would pass a check by publisher name alone. Each message therefore also
// carries the sender's own resolved name as a 32-bit FNV-1a hash (a string would allocate per cycle), and a
// message is taken when both agree with the one name allowed to speak:
//   - the publisher is that node itself (plain nodes), or the receiver's own process (nodelets in one manager);
//   - the hash is that of the allowed name.
// This guards against mistakes (a stray monitor, a forgotten rostopic pub), not against a malicious node.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace active_yoke {

// FNV-1a, 32 bit, of a resolved ROS name such as "/pilot/monitor".
constexpr std::uint32_t senderId(std::string_view name) {
  std::uint32_t h = 2166136261u;
  for (const char c : name) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 16777619u;
  }
  return h;
}

class SenderIdentity {
 public:
  // allowed: the resolved name of the one node/nodelet that may speak ("" = anyone, warned by the node).
  // own_process: this receiver's node name (ros::this_node::getName()).
  SenderIdentity(std::string allowed, std::string own_process);

  // The publisher name ROS gives and the message's sender hash.
  bool accepts(const std::string& publisher, std::uint32_t sender) const;

  const std::string& allowed() const { return allowed_; }
  bool open() const { return allowed_.empty(); }

 private:
  std::string allowed_;
  std::string own_process_;
  std::uint32_t allowed_id_;
};

}  // namespace active_yoke
