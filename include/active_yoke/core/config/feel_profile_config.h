// The feel profile schema (config/profiles/*.yaml, issue 20): YAML -> FeelProfile, every value checked with
// the message "<file>: <key> = <value>: must be <range> [<unit>]"; unknown keys are refused. A profile is
// found by name (config/profiles/<name>.yaml under the package root) or by path. docs/force_feel.md lists the keys.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "active_yoke/core/feel/feel_profile.h"

namespace active_yoke {

// Throws ConfigError (config_error.h). sample_time [s] of the loop bounds the cue frequencies.
FeelProfile parseFeelProfile(const YAML::Node& node, const std::string& source, double sample_time = 1e-3);
FeelProfile loadFeelProfile(const std::string& path, double sample_time = 1e-3);

// A path when it names a file (contains '/' or ends in .yaml), else <package_root>/config/profiles/<name>.yaml.
// Throws ConfigError naming the shipped profiles when the name is unknown.
std::string resolveFeelProfile(const std::string& name_or_path, const std::string& package_root);
// The names of config/profiles/*.yaml, sorted.
std::vector<std::string> shippedFeelProfiles(const std::string& package_root);

}  // namespace active_yoke
