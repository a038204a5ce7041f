// Objects of the control path built from validated configuration.
#include "active_yoke/core/config/factories.h"

#include <cmath>
#include <stdexcept>

#include "active_yoke/core/control/pd_controller.h"
#include "active_yoke/core/control/state_space_controller.h"
#include "config_reader.h"

namespace active_yoke {

using config_detail::formatNumber;

std::unique_ptr<PositionController> makeController(const ControllerConfig& config, double sample_time) {
  const std::string who = "controller '" + config.name + "'";
  if (!(std::isfinite(sample_time) && sample_time > 0.0)) {
    throw ConfigError(who + ": sample_time = " + formatNumber(sample_time) + ": must be a finite number > 0 [s]");
  }
  try {
    if (config.type == ControllerConfig::Type::kPd) {
      return std::make_unique<PdController>(config.pd, sample_time, config.name);
    }
    const StateSpace& sys = config.state_space.system;
    if (sys.isDiscrete() && std::abs(sys.sample_time - sample_time) > 1e-9 * sample_time) {
      throw ConfigError(who + ": state_space.sample_time = " + formatNumber(sys.sample_time) +
                        ": must equal the loop period " + formatNumber(sample_time) + " [s]");
    }
    return std::make_unique<StateSpaceController>(config.state_space, sample_time);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(who + ": " + e.what());
  }
}

ControlLawConfig makeControlLawConfig(const YokeConfig& yoke) {
  ControlLawConfig c;
  c.sample_time = yoke.samplePeriod();
  c.torque_limit = yoke.torque_limit;
  c.fade_in_time = yoke.fade_in_time;
  c.smoothing_time = yoke.smoothing_time;
  c.tare_on_start = yoke.tare_on_start;
  c.enable_torque_max = yoke.enable_torque_max;
  c.resume_time = yoke.resume_time;
  c.compensate_yoke = yoke.compensate_yoke;
  c.yoke_inertia = yoke.compensate_yoke ? yoke.plant.Jy : 0.0;
  c.friction_lead = yoke.compensate_yoke ? yoke.plant.f / yoke.plant.k : 0.0;
  return c;
}

}  // namespace active_yoke

