#pragma once

#include <optional>
#include <string>

namespace active_yoke {

// The nearest directory at or above `start` (a file or a directory) that holds config/yoke.yaml: the package
// root used to resolve a scenario's controller reference and, in the tools (no ROS), the default yoke config.
// A directory <d> with <d>/share/active_yoke/config/yoke.yaml (an install prefix) gives <d>/share/active_yoke.
std::optional<std::string> findPackageRoot(const std::string& start);

}  // namespace active_yoke
