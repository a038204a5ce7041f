// The simulated backend of the hardware node: the plant simulation (YokePlantSim, with the scenario's pilot and
// sensors), the drive's command delay and injected faults, behind the same interface as the CAN drive.
#pragma once

#include <memory>

#include "active_yoke/core/hardware/hardware_backend.h"
#include "active_yoke/core/sim/command_pipeline.h"
#include "active_yoke/core/sim/fault_injection.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"

namespace active_yoke {

class SimulatedDrive : public HardwareBackend {
 public:
  // `config.command_delay` is the drive's delay (modelled here, not in the plant). Throws std::invalid_argument
  // naming the field on a bad configuration.
  SimulatedDrive(const PlantSimConfig& config, const PilotModel& pilot, const FaultInjection& faults = {});

  const char* name() const override { return "sim"; }
  double samplePeriod() const override { return plant_->samplePeriod(); }
  BackendSample measure() override;
  void apply(double torque, bool drive_enabled) override;
  void advance() override { plant_->advance(); }

  const YokePlantSim& plant() const { return *plant_; }

  // Fault injection (issue 18 item 2): STO or an E-stop that cuts only the power stage. Like a CiA 402 drive
  // that left operation enabled by itself, the simulated drive applies no torque from the next command on, and
  // reports FAULT_DRIVE with the reason while the node keeps its old enable wish; only a disable followed by a
  // new enable brings the torque back (never the old wish).
  void cutPowerStage() { power_cut_ = true; }
  // The blocked-yoke fixture (issue 19): mounted where the yoke is (1e7 N.m/rad, critically damped on Jy:
  // applyBlockedFixture's values) or removed, from the next period on.
  void setFixture(bool mounted);
  bool limp() const { return limp_; }

 private:
  std::unique_ptr<YokePlantSim> plant_;
  CommandPipeline pipeline_;
  FaultInjection faults_;
  bool power_cut_ = false;  // injected, taken by the next apply()
  bool limp_ = false;       // out of operation by itself; until a disable
};

}  // namespace active_yoke
