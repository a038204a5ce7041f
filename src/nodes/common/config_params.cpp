#include "active_yoke/ros/config_params.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <ros/package.h>
#include <yaml-cpp/yaml.h>

#include "active_yoke/core/config/plant_overlay.h"
#include "active_yoke/core/config/server_tree_check.h"
#include "active_yoke/ros/param_helpers.h"

namespace active_yoke {
namespace params {

std::string packageDir() {
  const std::string dir = ros::package::getPath("active_yoke");
  if (dir.empty())
    throw ParamError("active_yoke: ros::package::getPath cannot find the package (source devel/setup.bash, or pass "
                     "absolute paths for ~config_file, ~controller_file and ~scenario_file)");
  return dir;
}

std::string resolvePackagePath(const std::string& path) {
  if (path.empty() || path.front() == '/' || std::ifstream(path).good()) return path;
  return packageDir() + "/" + path;
}

YAML::Node toYaml(const XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue& v = const_cast<XmlRpc::XmlRpcValue&>(value);  // XmlRpc's accessors are not const
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return YAML::Node(static_cast<bool>(v) ? "true" : "false");
    case XmlRpc::XmlRpcValue::TypeInt:
      return YAML::Node(std::to_string(static_cast<int>(v)));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      char text[32];
      std::snprintf(text, sizeof text, "%.17g", static_cast<double>(v));
      return YAML::Node(std::string(text));
    }
    case XmlRpc::XmlRpcValue::TypeString:
      return YAML::Node(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) seq.push_back(toYaml(v[i]));
      return seq;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto it = v.begin(); it != v.end(); ++it) map[it->first] = toYaml(it->second);
      return map;
    }
    default:
      return YAML::Node(YAML::NodeType::Null);
  }
}

namespace {

XmlRpc::XmlRpcValue scalarToXmlRpc(const YAML::Node& n) {
  const std::string& text = n.Scalar();
  // The type a YAML reader would give it: bool, int, double, else string.
  if (text == "true" || text == "false") return XmlRpc::XmlRpcValue(text == "true");
  try {
    std::size_t used = 0;
    const long long i = std::stoll(text, &used);
    if (used == text.size() && i >= INT32_MIN && i <= INT32_MAX) return XmlRpc::XmlRpcValue(static_cast<int>(i));
  } catch (const std::exception&) {
  }
  try {
    std::size_t used = 0;
    const double d = std::stod(text, &used);
    if (used == text.size()) return XmlRpc::XmlRpcValue(d);
  } catch (const std::exception&) {
  }
  return XmlRpc::XmlRpcValue(text);
}

}  // namespace

XmlRpc::XmlRpcValue toXmlRpc(const YAML::Node& node) {
  if (node.IsScalar()) return scalarToXmlRpc(node);
  XmlRpc::XmlRpcValue v;
  if (node.IsSequence()) {
    v.setSize(static_cast<int>(node.size()));
    for (std::size_t i = 0; i < node.size(); ++i) v[static_cast<int>(i)] = toXmlRpc(node[i]);
    return v;
  }
  if (node.IsMap()) {
    v.begin();  // makes it a struct even when empty
    for (auto it = node.begin(); it != node.end(); ++it) v[it->first.Scalar()] = toXmlRpc(it->second);
    return v;
  }
  return v;
}

namespace {

std::string dump(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

// The document for one configuration: a file named by ~<file_param>, else the parameter tree <tree_param> (found by
// searchParam when `search_upwards`, else in the private namespace only), else the package default file.
struct Document {
  YAML::Node node;
  std::string where;
  std::string file_key;  // the parameter that named the file, for messages ("" when from the server)
  // From the server: the file the launch loaded the tree from (`<tree>_file` next to it), "" if none named.
  std::string tree_file;
  std::string tree_file_key;
};

YAML::Node loadFile(const std::string& path, const std::string& key) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ParamError(key + " = '" + path + "': cannot open the file");
  } catch (const YAML::ParserException& e) {
    throw ParamError(key + " = '" + path + "': YAML syntax error: " + e.what());
  }
}

// Issue 18: a tree from the server is checked against the file the launch loaded it from (server_tree_check.h):
// the file itself through the schema (`parse`: duplicate and unknown keys), and no key in the tree the file lacks.
template <class Parse>
void checkTreeAgainstItsFile(const Document& d, Parse parse) {
  if (d.tree_file.empty()) return;
  const YAML::Node file = loadFile(d.tree_file, d.tree_file_key);
  try {
    parse(file, d.tree_file);
    requireTreeKeysInFile(d.node, d.where, file, d.tree_file);
  } catch (const std::exception& e) {
    throw ParamError(d.tree_file_key + ": " + e.what());
  }
}

Document findDocument(const ros::NodeHandle& pnh, const std::string& file_param, const std::string& tree_param,
                      bool search_upwards, const std::string& default_file) {
  Document d;
  std::string path;
  if (pnh.hasParam(file_param)) {
    path = resolvePackagePath(getString(pnh, file_param, ""));
    d.file_key = pnh.resolveName(file_param);
  } else {
    std::string key;
    const bool found = search_upwards ? pnh.searchParam(tree_param, key)
                                      : (pnh.hasParam(tree_param) && !(key = pnh.resolveName(tree_param)).empty());
    if (found) {
      XmlRpc::XmlRpcValue tree;
      if (!pnh.getParam(key, tree) || tree.getType() != XmlRpc::XmlRpcValue::TypeStruct)
        throw ParamError(key + ": must be a dictionary (the content of a configuration YAML file)");
      d.node = toYaml(tree);
      d.where = key;
      if (pnh.hasParam(key + "_file")) {
        d.tree_file_key = key + "_file";
        d.tree_file = resolvePackagePath(getString(pnh, d.tree_file_key, ""));
      }
      return d;
    }
    path = resolvePackagePath(default_file);
    d.file_key = pnh.resolveName(file_param) + " (default)";
  }
  d.node = loadFile(path, d.file_key);
  d.where = path;
  return d;
}

// A configuration read from a file is put on the parameter server, so `rosparam get` shows it wherever it came from.
void publishToServer(const ros::NodeHandle& pnh, const std::string& tree_param, const Document& d) {
  if (d.file_key.empty()) return;
  // The master replaces a dictionary value whole (rosmaster ParamDictionary.set_param), so no key of a tree left by
  // an earlier run survives, and no reader ever sees the tree missing.
  pnh.setParam(tree_param, toXmlRpc(d.node));
}

}  // namespace

YokeConfig loadYokeConfigParam(const ros::NodeHandle& pnh, ConfigSource* source) {
  const Document d = findDocument(pnh, "config_file", "yoke_config", true, "config/yoke.yaml");
  checkTreeAgainstItsFile(d, [](const YAML::Node& n, const std::string& w) { parseYokeConfig(n, w); });
  YokeConfig config;
  try {
    config = parseYokeConfig(d.node, d.where);
  } catch (const std::exception& e) {
    throw ParamError(d.file_key.empty() ? std::string(e.what()) : d.file_key + ": " + e.what());
  }
  const YokeConfig without_overlay = config;
  // Issue 19: an identified plant (yoke_identify's or the identify node's plant.yaml) over the configured one.
  std::string overlay, overlay_key = pnh.resolveName("plant_overlay"), summary;
  if (!pnh.getParam("plant_overlay", overlay)) {
    std::string found;
    if (pnh.searchParam("plant_overlay", found) && ros::NodeHandle().getParam(found, overlay)) overlay_key = found;
  }
  if (!overlay.empty()) {
    overlay = resolvePackagePath(overlay);
    try {
      config = applyPlantOverlay(config, overlay, &summary);
    } catch (const std::exception& e) {
      throw ParamError(overlay_key + " = '" + overlay + "': " + e.what());
    }
    ROS_INFO("%s: the IDENTIFIED plant is in force: %s", pnh.getNamespace().c_str(), summary.c_str());
  }
  AdmittanceParams adm = config.admittance;
  const auto overrideValue = [&pnh](const char* name, double& target) {
    if (pnh.hasParam(name)) target = getDouble(pnh, name, target, 0.0, 1e9, "SI: kg.m^2, N.m.s/rad, N.m/rad");
  };
  overrideValue("Ja", adm.Ja);
  overrideValue("Da", adm.Da);
  overrideValue("Ka", adm.Ka);
  if (const auto why = checkAdmittance(adm, config.admittance_limits))
    throw ParamError(pnh.getNamespace() + ": start-up impedance (~Ja, ~Da, ~Ka or admittance in " + d.where +
                     "): " + *why);
  config.admittance = adm;
  publishToServer(pnh, "yoke_config", d);
  if (source) {
    *source = ConfigSource{d.where, dump(d.node), overlay, summary, without_overlay};
    if (!overlay.empty()) source->yaml_text += "\n# " + summary + "\n";
  }
  return config;
}

ControllerConfig loadControllerConfigParam(const ros::NodeHandle& pnh, ConfigSource* source) {
  const Document d =
      findDocument(pnh, "controller_file", "position_controller", false, "config/controllers/pd.yaml");
  checkTreeAgainstItsFile(d, [](const YAML::Node& n, const std::string& w) { parseControllerConfig(n, w); });
  ControllerConfig config;
  try {
    config = parseControllerConfig(d.node, d.where);
  } catch (const std::exception& e) {
    throw ParamError(d.file_key.empty() ? std::string(e.what()) : d.file_key + ": " + e.what());
  }
  publishToServer(pnh, "position_controller", d);
  if (source) {
    *source = ConfigSource();
    source->where = d.where;
    source->yaml_text = dump(d.node);
  }
  return config;
}

BenchConfig loadBenchConfigParam(const ros::NodeHandle& pnh, ConfigSource* source) {
  const Document d = findDocument(pnh, "bench_config_file", "bench_config", true, "config/bench.yaml");
  checkTreeAgainstItsFile(d, [](const YAML::Node& n, const std::string& w) { parseBenchConfig(n, w); });
  BenchConfig config;
  try {
    config = parseBenchConfig(d.node, d.where);
  } catch (const std::exception& e) {
    throw ParamError(d.file_key.empty() ? std::string(e.what()) : d.file_key + ": " + e.what());
  }
  publishToServer(pnh, "bench_config", d);
  if (source) {
    *source = ConfigSource();
    source->where = d.where;
    source->yaml_text = dump(d.node);
  }
  return config;
}

}  // namespace params
}  // namespace active_yoke
