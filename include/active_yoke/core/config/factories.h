// The control path's objects built from validated configuration.
#pragma once

#include <memory>

#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/control/control_law.h"
#include "active_yoke/core/control/position_controller.h"

namespace active_yoke {

// Builds the inner controller at the given period (throws ConfigError on an inconsistent config).
std::unique_ptr<PositionController> makeController(const ControllerConfig& config, double sample_time);
ControlLawConfig makeControlLawConfig(const YokeConfig& yoke);

}  // namespace active_yoke
