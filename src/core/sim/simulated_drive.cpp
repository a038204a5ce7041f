#include "active_yoke/core/sim/simulated_drive.h"

#include <cmath>

#include "active_yoke/core/safety/command_guard.h"

namespace active_yoke {

namespace {
PlantSimConfig withoutDelay(PlantSimConfig c) {
  c.command_delay = 0;
  return c;
}
}  // namespace

SimulatedDrive::SimulatedDrive(const PlantSimConfig& config, const PilotModel& pilot, const FaultInjection& faults)
    : plant_(std::make_unique<YokePlantSim>(withoutDelay(config), pilot)),
      pipeline_(config.command_delay),
      faults_(faults) {}

void SimulatedDrive::setFixture(bool mounted) {
  constexpr double kStiffness = 1e7;  // the value of applyBlockedFixture (core/config/scenario_config)
  plant_->setFixture(mounted ? kStiffness : 0.0,
                     mounted ? 2.0 * std::sqrt(kStiffness * plant_->config().plant.Jy) : 0.0);
}

BackendSample SimulatedDrive::measure() {
  const PlantMeasurement m = plant_->measure();
  BackendSample s;
  s.cycle = m.cycle;
  s.t = m.t;
  s.theta_m = m.theta_m;
  s.omega_m = m.omega_m;
  s.torque_applied = pipeline_.next();
  InjectedMeasurement im{m.theta_y, m.theta_m, m.torque_measured, plant_->motorCurrent(s.torque_applied)};
  s.fault_bits = faults_.apply(m.t, im);
  s.theta_y = im.theta_y;
  s.theta_m = im.theta_m;
  s.torque_measured = im.torque_measured;
  s.motor_current = im.motor_current;
  s.publish = !faults_.suppressPublishing(m.t);
  if (limp_) {
    s.fault_bits |= fault::kDrive;
    if (s.fault_text == nullptr || s.fault_text[0] == '\0')
      s.fault_text = "the simulated drive left operation enabled by itself (power stage cut): disable, then enable";
  }
  return s;
}

void SimulatedDrive::apply(double torque, bool drive_enabled) {
  if (!drive_enabled) {
    limp_ = false;  // the node dropped its wish: a new enable may bring the torque back
    pipeline_.clear();
    plant_->command(0.0);
    return;
  }
  if (power_cut_) {
    power_cut_ = false;
    limp_ = true;
  }
  if (limp_) {  // never walked back on the old wish
    pipeline_.clear();
    plant_->command(0.0);
    return;
  }
  plant_->command(pipeline_.push(torque));
}

}  // namespace active_yoke
