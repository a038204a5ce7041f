// The configuration of a node from the parameter server, validated by the same schema (and with the same
// messages) as the YAML files of the tools.
//
// Where a node finds config/yoke.yaml's content, first match wins:
//   1. ~config_file: a YAML file (for nodes started without the launch files); its content is then written to
//      ~yoke_config so that `rosparam get` shows what is in force;
//   2. the parameter `yoke_config` found by searchParam from the node's private namespace upwards: the launch
//      files load config/yoke.yaml to /<yoke>/yoke_config (each yoke) and /yoke_config (the nodes of both);
//   3. <package>/config/yoke.yaml.
// The inner controller likewise: ~controller_file, else ~position_controller, else config/controllers/pd.yaml.
// Not for the real-time path (allocates, talks to the master).
#pragma once

#include <optional>
#include <string>

#include <ros/ros.h>

#include "active_yoke/core/config/bench_config.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"

namespace YAML {
class Node;
}

namespace active_yoke {
namespace params {

// The package directory (ros::package::getPath; throws ParamError when ROS cannot find the package).
std::string packageDir();
// Absolute paths and paths that exist relative to the working directory are kept; other relative paths are
// taken relative to the package directory ("config/yoke.yaml").
std::string resolvePackagePath(const std::string& path);

// Parameter-server values <-> YAML (numbers keep full precision; a rosparam-loaded "1e-3", a string to PyYAML,
// reads back as the number it was written as).
YAML::Node toYaml(const XmlRpc::XmlRpcValue& value);
XmlRpc::XmlRpcValue toXmlRpc(const YAML::Node& node);

// A configuration document and where it came from ("/pilot/yoke_config" or a file path), for messages.
struct ConfigSource {
  std::string where;
  std::string yaml_text;  // the document as loaded, for the latched configuration topic and the session report
  // An identified plant loaded over the yoke config (issue 19: ~plant_overlay, or `plant_overlay` found by
  // searchParam upwards; empty = none): its file, the line saying what changed, and the config without it (the
  // simulated physics of the sim backend is the configured plant, not what an identification believes).
  std::string plant_overlay;
  std::string overlay_summary;
  YokeConfig without_overlay;
};

// The yoke configuration in force (with the identified plant overlay when one is named: applyPlantOverlay,
// logged once), plus the optional launch overrides ~Ja [kg.m^2], ~Da [N.m.s/rad],
// ~Ka [N.m/rad] of the start-up impedance (checked against admittance_limits; a negative value is refused).
// Throws ParamError naming the parameter, the value and the allowed range.
YokeConfig loadYokeConfigParam(const ros::NodeHandle& pnh, ConfigSource* source = nullptr);
ControllerConfig loadControllerConfigParam(const ros::NodeHandle& pnh, ConfigSource* source = nullptr);
// config/bench.yaml (the CAN side): ~bench_config_file, else `bench_config` searched upwards (the launch files
// load it to /bench_config), else <package>/config/bench.yaml.
BenchConfig loadBenchConfigParam(const ros::NodeHandle& pnh, ConfigSource* source = nullptr);

}  // namespace params
}  // namespace active_yoke
