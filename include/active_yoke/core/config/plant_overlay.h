// An identified plant over the configured one (issue 19): the `plant.yaml` that yoke_identify writes (`plant:`,
// `intervals:`, `verdict:`) loaded over config/yoke.yaml's plant without editing it. The nodes' `plant_overlay`
// parameter is meant to name such a file (docs/identification.md: not wired into the nodes yet).
#pragma once

#include <string>

#include "active_yoke/core/config/yoke_config.h"

namespace active_yoke {

// `yoke` with the overlay's plant.{k, f, Jm, Jy} and motor_kt in place of its own (keys absent keep the yoke
// config's; coulomb_friction and torque_offset are read and checked but the loop has no use for them). The
// cross-field rules that involve the plant are checked again (with compensation, admittance.Ja and
// admittance_limits.Ja_min must stay above the new Jy). Throws ConfigError naming the file, the key, the value and
// the allowed range. `summary`, when given, receives one line saying what changed, for the node to log.
YokeConfig applyPlantOverlay(const YokeConfig& yoke, const std::string& overlay_path, std::string* summary = nullptr);

}  // namespace active_yoke
