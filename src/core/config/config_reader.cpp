#include "config_reader.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "active_yoke/core/config/config_error.h"

namespace active_yoke {
namespace config_detail {

YAML::Node loadYamlFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ": YAML syntax error: " + e.what());
  }
}

// Fails unless `value` (of `key`) <= `limit` (of `limit_key`): a cross-field rule.
void requireAtMost(const Section& s, const std::string& key, double value, const std::string& limit_key,
                   double limit, const std::string& unit) {
  if (!(value <= limit)) {
    s.fail(s.keyPath(key) + " = " + formatNumber(value) + ": must be a finite number <= " + limit_key + " = " +
           formatNumber(limit) + " [" + unit + "]");
  }
}

AdmittanceParams readAdmittance(const Section& s, AdmittanceParams p) {
  p.Ja = s.number("Ja", positive(), "kg.m^2", p.Ja);
  p.Da = s.number("Da", nonNegative(), "N.m.s/rad", p.Da);
  p.Ka = s.number("Ka", nonNegative(), "N.m/rad", p.Ka);
  return p;
}

namespace {
std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s;
}

bool readDouble(const YAML::Node& n, double* out) {
  if (!n.IsScalar()) return false;
  try {
    *out = n.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

// An absent key yields an invalid yaml-cpp node that cannot even be assigned to: replace it by an empty map.
YAML::Node mapOrEmpty(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return YAML::Node(YAML::NodeType::Map);
  return n;
}
}  // namespace

Section::Section(const YAML::Node& node, std::string source, std::string path, std::vector<std::string> allowed)
    : node_(mapOrEmpty(node)), source_(std::move(source)), path_(std::move(path)), allowed_(std::move(allowed)) {
  if (!node_.IsMap()) {
    fail((path_.empty() ? std::string("the document") : path_) + " = " + show(node) +
         ": must be a mapping with keys: " + joined(allowed_));
  }
  std::vector<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) fail("key '" + keyPath(key) + "' appears twice");
    seen.push_back(key);
  }
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
      fail("unknown key '" + keyPath(key) + "'; allowed keys " +
           (path_.empty() ? std::string("at the top level") : "in '" + path_ + "'") + ": " + joined(allowed_));
    }
  }
}

std::string Section::keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

bool Section::has(const std::string& key) const {
  const YAML::Node n = get(key);
  return n.IsDefined();
}

YAML::Node Section::get(const std::string& key) const {
  const YAML::Node& cn = node_;
  return cn[key];
}

std::string Section::show(const YAML::Node& n) {
  if (!n.IsDefined()) return "<missing>";
  if (n.IsNull()) return "null";
  if (n.IsSequence()) return "<a list>";
  if (n.IsMap()) return "<a mapping>";
  return n.Scalar();
}

void Section::fail(const std::string& message) const { throw ConfigError(source_ + ": " + message); }

void Section::failValue(const std::string& key, const std::string& must) const {
  fail(quote(key) + ": must be " + must);
}

std::string Section::quote(const std::string& key) const { return keyPath(key) + " = " + show(get(key)); }

void Section::requireKey(const std::string& key, const std::string& what) const {
  if (!has(key)) fail("missing required key '" + keyPath(key) + "' (" + what + ")");
}

double Section::number(const std::string& key, const Bound& bound, const std::string& unit, double fallback) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined()) return fallback;
  double v = 0.0;
  if (!readDouble(n, &v) || !bound.contains(v)) failValue(key, bound.describe() + " [" + unit + "]");
  return v;
}

double Section::requiredNumber(const std::string& key, const Bound& bound, const std::string& unit) const {
  requireKey(key, bound.describe() + " [" + unit + "]");
  return number(key, bound, unit, 0.0);
}

long long Section::integer(const std::string& key, long long lo, long long hi, const std::string& unit,
                           long long fallback) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined()) return fallback;
  long long v = 0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<long long>();  // integer syntax only: "1.5" and "1e3" are refused
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || v < lo || v > hi) {
    failValue(key, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] [" + unit + "]");
  }
  return v;
}

bool Section::boolean(const std::string& key, bool fallback) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined()) return fallback;
  bool v = false;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) failValue(key, "true or false");
  return v;
}

std::string Section::string(const std::string& key, const std::string& fallback) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined()) return fallback;
  if (!n.IsScalar()) failValue(key, "a string");
  return n.Scalar();
}

std::string Section::requiredString(const std::string& key) const {
  requireKey(key, "a string");
  return string(key, "");
}

std::string Section::choice(const std::string& key, const std::vector<std::string>& choices,
                            const std::string& fallback) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined()) return fallback;
  if (!n.IsScalar() || std::find(choices.begin(), choices.end(), n.Scalar()) == choices.end()) {
    failValue(key, "one of: " + joined(choices));
  }
  return n.Scalar();
}

std::string Section::requiredChoice(const std::string& key, const std::vector<std::string>& choices) const {
  requireKey(key, "one of: " + joined(choices));
  return choice(key, choices, "");
}

Section Section::child(const std::string& key, std::vector<std::string> allowed) const {
  return Section(get(key), source_, keyPath(key), std::move(allowed));
}

std::vector<Section> Section::list(const std::string& key, const std::vector<std::string>& allowed) const {
  const YAML::Node n = get(key);
  std::vector<Section> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) failValue(key, "a list of mappings with keys: " + joined(allowed));
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node item = n[i];
    const std::string p = keyPath(key) + "[" + std::to_string(i) + "]";
    if (!item.IsMap()) fail(p + " = " + show(item) + ": must be a mapping with keys: " + joined(allowed));
    out.emplace_back(item, source_, p, allowed);
  }
  return out;
}

Eigen::MatrixXd Section::requiredMatrix(const std::string& key) const {
  const std::string what = "a matrix written as a list of rows, e.g. [[1, 2], [3, 4]]";
  requireKey(key, what);
  const YAML::Node n = get(key);
  if (!n.IsSequence() || n.size() == 0) failValue(key, what);
  const std::size_t rows = n.size();
  std::size_t cols = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    if (!n[r].IsSequence() || n[r].size() == 0) failValue(key, what + " (row " + std::to_string(r) + " is not a list)");
    if (r == 0) cols = n[r].size();
    if (n[r].size() != cols) {
      failValue(key, what + " with rows of equal length (row 0 has " + std::to_string(cols) + " entries, row " +
                         std::to_string(r) + " has " + std::to_string(n[r].size()) + ")");
    }
  }
  Eigen::MatrixXd m(rows, cols);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      double v = 0.0;
      if (!readDouble(n[r][c], &v) || !std::isfinite(v)) {
        fail(keyPath(key) + "[" + std::to_string(r) + "][" + std::to_string(c) + "] = " + show(n[r][c]) +
             ": must be a finite number");
      }
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = v;
    }
  }
  return m;
}

Eigen::VectorXd Section::vector(const std::string& key, int size, const Eigen::VectorXd& fallback,
                                const std::string& unit) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined()) return fallback;
  const std::string what = "a list of " + std::to_string(size) + " finite numbers [" + unit + "]";
  if (!n.IsSequence() || n.size() != static_cast<std::size_t>(size)) failValue(key, what);
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) {
    double x = 0.0;
    if (!readDouble(n[i], &x) || !std::isfinite(x)) {
      fail(keyPath(key) + "[" + std::to_string(i) + "] = " + show(n[i]) + ": must be a finite number [" + unit + "]");
    }
    v(i) = x;
  }
  return v;
}

}  // namespace config_detail
}  // namespace active_yoke
