#include "active_yoke/core/can/virtual_sensor_module.h"

#include "active_yoke/core/can/cia401.h"
#include "active_yoke/core/can/cob_id.h"

namespace active_yoke {
namespace can {

VirtualSensorModule::VirtualSensorModule(const VirtualSensorConfig& c)
    : c_(c),
      sdo_(c.node_id, od_),
      nmt_(c.node_id, od_),
      tpdo1_(PdoConfig{"tpdo1", tpdoCobId(c.tpdo_number, c.node_id), {{"ain1", "int16", 0, 1}, {"ain2", "int16", 2, 1}}}),
      tpdo_comm_index_(static_cast<std::uint16_t>(0x1800 + c.tpdo_number - 1)) {
  od_.addInteger(0x1000, 0, 4, OdAccess::kConst, 0x00040191);  // CiA 401 device, analogue inputs (bit 18)
  od_.addInteger(0x1001, 0, 1, OdAccess::kReadOnly, 0);
  od_.addString(0x1008, 0, OdAccess::kConst, c.device_name);
  od_.addInteger(0x1017, 0, 2, OdAccess::kReadWrite, c.heartbeat_ms);
  od_.addInteger(0x1018, 0, 1, OdAccess::kConst, 4);  // identity: vendor, product, revision, serial
  for (std::uint8_t sub = 1; sub <= 4; ++sub) od_.addInteger(0x1018, sub, 4, OdAccess::kReadOnly, c.identity[sub - 1]);
  od_.addInteger(tpdo_comm_index_, 2, 1, OdAccess::kReadWrite, c.transmission_type);  // transmission type
  od_.addInteger(kAnalogInput16Index, 0, 1, OdAccess::kConst, 2);
  od_.addInteger(kAnalogInput16Index, 1, 2, OdAccess::kReadOnly, 0);
  od_.addInteger(kAnalogInput16Index, 2, 2, OdAccess::kReadOnly, 0);
}

void VirtualSensorModule::powerOn(double now_s, FrameSink& sink) {
  powered_ = true;
  nmt_.bootUp(now_s, sink);
}

void VirtualSensorModule::setInputs(std::int16_t channel1, std::int16_t channel2) {
  od_.set(kAnalogInput16Index, 1, static_cast<std::uint16_t>(channel1));
  od_.set(kAnalogInput16Index, 2, static_cast<std::uint16_t>(channel2));
}

void VirtualSensorModule::onFrame(const CanFrame& f, double now_s, FrameSink& sink) {
  if (!powered_ || isErrorFrame(f) || isExtended(f)) return;
  const NmtSlave::Event e = nmt_.onFrame(f);
  if (e == NmtSlave::Event::kReset) nmt_.bootUp(now_s, sink);
  if (e != NmtSlave::Event::kNotNmt) return;
  if (nmt_.state() != NmtState::kStopped && sdo_.onFrame(f, sink)) return;
  if (nmt_.state() != NmtState::kOperational || frameId(f) != kSyncCobId || tpdos_suppressed_) return;
  const std::uint32_t tt = od_.get(tpdo_comm_index_, 2);
  ++syncs_;
  if (tt < 1 || tt > 240 || syncs_ % tt != 0) return;  // not synchronous (event-driven), or not this SYNC
  const double v[2] = {static_cast<double>(static_cast<std::int16_t>(od_.get(kAnalogInput16Index, 1))),
                       static_cast<double>(static_cast<std::int16_t>(od_.get(kAnalogInput16Index, 2)))};
  CanFrame out;
  if (tpdo1_.encode(v, 2, out)) sink.send(out);
}

void VirtualSensorModule::poll(double now_s, FrameSink& sink) {
  if (powered_) nmt_.poll(now_s, sink, heartbeat_stopped_);
}

}  // namespace can
}  // namespace active_yoke
