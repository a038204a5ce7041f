// Queue sizes of the suite's per-cycle topics: every publisher's, and the subscriptions that must see every
// message (the monitor's: its I2t model integrates every state).
//
// roscpp drops the oldest message of a TCP subscriber's outgoing queue once it holds `queue` messages that the
// publisher's poll thread has not yet written to the socket. The per-cycle topics have one TCP subscriber that
// is off the lockstep's critical path (rosbag record, rostopic, the coupling node), so nothing slows the loop
// down when that poll thread is descheduled on a loaded machine, and a queue of a few messages loses runs of
// cycles. A second of messages at 1 kHz covers such a pause; it costs a few hundred kB per subscriber, and only
// while a subscriber lags.
#pragma once

#include <cstdint>

namespace active_yoke {

constexpr std::uint32_t kCycleTopicQueue = 1000;  // per-cycle topics: hw/state, hw/command, ... [messages]

}  // namespace active_yoke
