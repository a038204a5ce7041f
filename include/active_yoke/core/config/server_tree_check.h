// A configuration tree that a launch file put on the ROS parameter server (`rosparam load`), checked against the
// YAML file it was loaded from (issue 18, minor). `rosparam load` takes the last of two duplicate keys without a
// word and never deletes: a key an earlier launch left on a persistent master stays in the tree, and a node that
// reads the tree would take it for configuration. So the launch files also name the file (`<tree>_file`, e.g.
// /pilot/yoke_config_file next to /pilot/yoke_config); the node parses the file itself with the schema's loader
// (duplicate and unknown keys refused, naming the key) and requires every key of the tree to be one of the file's.
// Launch overrides of keys the file has (compensate_yoke:=) keep their value; a key the file lacks is refused.
// ROS-free: the node passes both as YAML.
#pragma once

#include <string>

namespace YAML {
class Node;
}

namespace active_yoke {

// Throws ConfigError naming the first key of `tree` (as a parameter name under `tree_name`) that `file` lacks,
// with `file_path` and what to do. Lists are compared element by element (an element beyond the file's is extra).
void requireTreeKeysInFile(const YAML::Node& tree, const std::string& tree_name, const YAML::Node& file,
                           const std::string& file_path);

}  // namespace active_yoke
