// A CiA 401 analogue input module simulated on the CAN level (the bench's torque sensor and potentiometer
// module): NMT slave with boot-up and heartbeat, SDO server over its object dictionary (0x1000 = 0x00040191:
// profile 401 with the analogue-input bit 18,
// 0x6401:1..n INTEGER16), and TPDO1 = 0x6401:1, 0x6401:2 on every SYNC while operational.
#pragma once

#include <cstdint>
#include <string>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/identity.h"
#include "active_yoke/core/can/nmt_slave.h"
#include "active_yoke/core/can/object_dictionary.h"
#include "active_yoke/core/can/pdo_mapping.h"
#include "active_yoke/core/can/sdo_server.h"

namespace active_yoke {
namespace can {

struct VirtualSensorConfig {
  std::uint8_t node_id = 0x11;
  std::string device_name = "active_yoke virtual CiA 401 analogue input module";
  std::uint16_t heartbeat_ms = 100;  // 0x1017 at power-on [ms]
  // Which TPDO carries the analogue inputs, and its transmission type at power-on (0x1800 + n-1 : 02):
  // 1..240 = every that many SYNCs, else (0xFF, event-driven) not on SYNC. The defaults are the bench's module;
  // {2, 0xFF} is a typical third-party CiA 401 module (analogue inputs on TPDO2, 0x280 + id, until configured).
  unsigned tpdo_number = 1;
  std::uint8_t transmission_type = 1;
  // 0x1018 identity: vendor ID, product code, revision number, serial number (config/bench.yaml
  // sensor.identity gives the first three).
  std::uint32_t identity[4] = {kVirtualVendorId, 0x00000191, 0x00010000, 0x00000001};
};

class VirtualSensorModule {
 public:
  explicit VirtualSensorModule(const VirtualSensorConfig& config = VirtualSensorConfig());

  void powerOn(double now_s, FrameSink& sink);
  void onFrame(const CanFrame& frame, double now_s, FrameSink& sink);
  void poll(double now_s, FrameSink& sink);

  // The converter readings [counts] sampled at the next SYNC (0x7FFF / 0x8000: over- / under-range).
  void setInputs(std::int16_t channel1, std::int16_t channel2);

  void setHeartbeatStopped(bool stopped) { heartbeat_stopped_ = stopped; }
  void setTpdosSuppressed(bool suppressed) { tpdos_suppressed_ = suppressed; }
  SdoServer& sdoServer() { return sdo_; }
  NmtState nmtState() const { return nmt_.state(); }
  ObjectDictionary& od() { return od_; }

 private:
  VirtualSensorConfig c_;
  ObjectDictionary od_;
  SdoServer sdo_;
  NmtSlave nmt_;
  PdoCodec tpdo1_;
  bool powered_ = false;
  bool heartbeat_stopped_ = false;
  bool tpdos_suppressed_ = false;
  std::uint16_t tpdo_comm_index_;
  std::uint64_t syncs_ = 0;
};

}  // namespace can
}  // namespace active_yoke
