// A start-up configuration as a list of SDO writes (index, sub-index, size, value), run in order by one
// SdoClient without blocking: poll it until done() or failed(). The first abort or timeout stops it with a
// message naming the node, the object (index:sub-index) and the abort text or the timeout, as issue 10
// requires before a drive is ever enabled. The list comes from configuration, so another drive model is
// configured without a code change.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "active_yoke/core/can/sdo_client.h"

namespace active_yoke {
namespace can {

struct SdoWrite {
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  std::uint8_t size = 0;     // 1, 2 or 4 bytes
  std::uint32_t value = 0;   // little-endian on the wire
  std::string what;          // why it is written, for messages ("modes of operation = CST")
};

// Throws std::invalid_argument naming the entry, the field and the allowed values (size not 1/2/4, a value
// that does not fit the size).
void validateSdoWrites(const std::vector<SdoWrite>& writes);

class SdoSequence {
 public:
  // Takes the client of the node (not owned; it must outlive the sequence and be idle).
  SdoSequence(SdoClient& client, std::vector<SdoWrite> writes);

  // Starts the next write when the previous one is done; call with every received frame offered to the
  // client first (client.onFrame). Returns true while still running.
  bool poll(double now_s, FrameSink& sink);

  bool done() const { return next_ == writes_.size() && !failed_ && !client_.busy(); }
  bool failed() const { return failed_; }
  const std::string& error() const { return error_; }  // empty unless failed()
  std::size_t completed() const { return completed_; }

 private:
  SdoClient& client_;
  std::vector<SdoWrite> writes_;
  std::size_t next_ = 0;
  std::size_t completed_ = 0;
  bool started_ = false;
  bool failed_ = false;
  std::string error_;
};

// The drive's own safety and mode, from the configuration: modes of operation 0x6060 = 10 (CST), the
// abort-connection option 0x6007 = 3 (quick stop), the consumer of the master's heartbeat 0x1016:1, its own
// producer time 0x1017, and the torque and current limits 0x6072 / 0x6073 [per mille].
std::vector<SdoWrite> driveSafetyWrites(std::uint8_t master_node_id, std::uint16_t master_heartbeat_consumer_ms,
                                        std::uint16_t drive_heartbeat_ms, std::uint16_t max_torque_per_mille,
                                        std::uint16_t max_current_per_mille);

}  // namespace can
}  // namespace active_yoke
