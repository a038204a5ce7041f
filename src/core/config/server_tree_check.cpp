#include "active_yoke/core/config/server_tree_check.h"

#include <yaml-cpp/yaml.h>

#include "active_yoke/core/config/config_error.h"

namespace active_yoke {

namespace {

void compare(const YAML::Node& tree, const YAML::Node& file, const std::string& name, const std::string& file_path) {
  const auto refuse = [&](const std::string& key) {
    throw ConfigError(key + ": on the parameter server but not in " + file_path + " (loaded there as " + name +
                      "): a key left by an earlier launch on a persistent master, or a misspelled override; only "
                      "the file's keys are configuration (restart the master, or rosparam delete " + key + ")");
  };
  if (tree.IsMap()) {
    for (auto it = tree.begin(); it != tree.end(); ++it) {
      const std::string key = it->first.Scalar();
      const std::string path = name + "/" + key;
      const YAML::Node in_file = file.IsMap() ? file[key] : YAML::Node();
      if (!in_file.IsDefined()) refuse(path);
      compare(it->second, in_file, path, file_path);
    }
  } else if (tree.IsSequence() && file.IsSequence()) {
    for (std::size_t i = 0; i < tree.size(); ++i) {
      const std::string path = name + "[" + std::to_string(i) + "]";
      if (i >= file.size()) refuse(path);
      compare(tree[i], file[i], path, file_path);
    }
  }
  // Scalars (and a scalar over a list): a value, overridable by the launch; the schema checks it.
}

}  // namespace

void requireTreeKeysInFile(const YAML::Node& tree, const std::string& tree_name, const YAML::Node& file,
                           const std::string& file_path) {
  compare(tree, file, tree_name, file_path);
}

}  // namespace active_yoke
