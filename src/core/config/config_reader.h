// Private helper of the configuration loader: typed, checked access to one YAML mapping. Every accessor
// knows the full key path and the source file, so any error reads
//   "<source>: <path> = <value>: must be <what is allowed> [<unit>]"
// and unknown keys are rejected with the list of allowed ones (a misspelled key must never be ignored).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "active_yoke/core/control/admittance_model.h"
#include "active_yoke/core/util/bound.h"

namespace active_yoke {
namespace config_detail {

using ::active_yoke::anyNumber;
using ::active_yoke::atLeast;
using ::active_yoke::Bound;
using ::active_yoke::closed;
using ::active_yoke::formatNumber;
using ::active_yoke::nonNegative;
using ::active_yoke::positive;

// Reads a YAML file; a missing file or a syntax error is a ConfigError naming the path.
YAML::Node loadYamlFile(const std::string& path);


class Section {
 public:
  // `node` must be a mapping (or absent/null, which reads as empty); keys outside `allowed` are an error.
  Section(const YAML::Node& node, std::string source, std::string path, std::vector<std::string> allowed);

  bool has(const std::string& key) const;
  std::string keyPath(const std::string& key) const;
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

  [[noreturn]] void fail(const std::string& message) const;  // prefixes the source
  [[noreturn]] void failValue(const std::string& key, const std::string& must) const;
  // "<path> = <value as written>" for the message of a cross-field check.
  std::string quote(const std::string& key) const;

  double number(const std::string& key, const Bound& bound, const std::string& unit, double fallback) const;
  double requiredNumber(const std::string& key, const Bound& bound, const std::string& unit) const;
  long long integer(const std::string& key, long long lo, long long hi, const std::string& unit,
                    long long fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  std::string requiredString(const std::string& key) const;
  // One of `choices`; the message lists them.
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback) const;
  std::string requiredChoice(const std::string& key, const std::vector<std::string>& choices) const;

  Section child(const std::string& key, std::vector<std::string> allowed) const;
  // A list of mappings (absent = empty).
  std::vector<Section> list(const std::string& key, const std::vector<std::string>& allowed) const;
  // A matrix written as a list of rows of finite numbers, all rows of equal length.
  Eigen::MatrixXd requiredMatrix(const std::string& key) const;
  // A list of exactly `size` finite numbers.
  Eigen::VectorXd vector(const std::string& key, int size, const Eigen::VectorXd& fallback,
                         const std::string& unit) const;

  void requireKey(const std::string& key, const std::string& what) const;

 private:
  YAML::Node get(const std::string& key) const;
  static std::string show(const YAML::Node& n);

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::vector<std::string> allowed_;
};

// Fails unless `value` (of `key`) <= `limit` (of `limit_key`): a cross-field rule.
void requireAtMost(const Section& s, const std::string& key, double value, const std::string& limit_key,
                   double limit, const std::string& unit);

// Ja, Da, Ka of a mapping, each defaulting to `p`'s (shared by the yoke and scenario schemas).
AdmittanceParams readAdmittance(const Section& s, AdmittanceParams p);

}  // namespace config_detail
}  // namespace active_yoke
