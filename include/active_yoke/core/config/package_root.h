#pragma once

#include <optional>
#include <string>

namespace active_yoke {

// The nearest directory at or above `start` (a file or a directory) that holds config/yoke.yaml: the package
// root used to resolve a scenario's controller reference and, in the tools (no ROS), the default yoke config.
// A directory <d> with <d>/share/active_yoke/config/yoke.yaml (an install prefix) gives <d>/share/active_yoke.
std::optional<std::string> findPackageRoot(const std::string& start);

// The package root of the running program (/proc/self/exe: <root>/build/devel/lib/active_yoke/<program> in a
// build tree, <prefix>/lib/active_yoke/<program> in an install space), for references that the file naming them
// cannot resolve (a scenario written outside the package).
std::optional<std::string> findPackageRootOfThisProgram();

}  // namespace active_yoke
