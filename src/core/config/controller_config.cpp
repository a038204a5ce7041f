// The schema of config/controllers/*.yaml.
#include "active_yoke/core/config/controller_config.h"

#include <string>

#include <yaml-cpp/yaml.h>

#include "config_reader.h"

namespace active_yoke {

using namespace config_detail;  // the checked readers of config_reader.h

ControllerConfig parseControllerConfig(const YAML::Node& node, const std::string& source) {
  const Section top(node, source, "", {"type", "name", "description", "pd", "state_space"});
  ControllerConfig c;
  const std::string type = top.requiredChoice("type", {"pd", "state_space"});
  c.type = type == "pd" ? ControllerConfig::Type::kPd : ControllerConfig::Type::kStateSpace;
  c.name = top.string("name", type);
  c.description = top.string("description", "");
  const std::string other = type == "pd" ? "state_space" : "pd";
  if (top.has(other)) {
    top.fail("key '" + other + "' given but type = " + type + ": remove it or set type: " + other);
  }
  top.requireKey(type, "the " + type + " controller's parameters");

  if (c.type == ControllerConfig::Type::kPd) {
    const Section pd = top.child("pd", {"Kp", "Kv", "tau_v"});
    c.pd.Kp = pd.requiredNumber("Kp", nonNegative(), "N.m/rad");
    c.pd.Kv = pd.requiredNumber("Kv", nonNegative(), "N.m.s/rad");
    c.pd.tau_v = pd.number("tau_v", positive(), "s", c.pd.tau_v);
    return c;
  }

  const Section ss = top.child("state_space", {"A", "B", "C", "D", "domain", "sample_time", "input_scale",
                                               "output_scale", "prewarp_rad_s"});
  const Eigen::MatrixXd A = ss.requiredMatrix("A");
  const Eigen::MatrixXd B = ss.requiredMatrix("B");
  const Eigen::MatrixXd C = ss.requiredMatrix("C");
  const Eigen::MatrixXd D = ss.requiredMatrix("D");
  const long n = static_cast<long>(A.rows());
  auto shape = [](const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + " x " + std::to_string(m.cols()); };
  const std::string why_n = " (n = " + std::to_string(n) + " states from A; inputs theta_ref - theta_y, theta_m, C_mes)";
  if (A.cols() != n) ss.fail(ss.keyPath("A") + " = <" + shape(A) + " matrix>: must be square, n x n");
  if (B.rows() != n || B.cols() != 3) {
    ss.fail(ss.keyPath("B") + " = <" + shape(B) + " matrix>: must be " + std::to_string(n) + " x 3" + why_n);
  }
  if (C.rows() != 1 || C.cols() != n) {
    ss.fail(ss.keyPath("C") + " = <" + shape(C) + " matrix>: must be 1 x " + std::to_string(n) + why_n);
  }
  if (D.rows() != 1 || D.cols() != 3) ss.fail(ss.keyPath("D") + " = <" + shape(D) + " matrix>: must be 1 x 3" + why_n);

  const std::string domain = ss.requiredChoice("domain", {"continuous", "discrete"});
  double ts = 0.0;
  if (domain == "discrete") {
    ts = ss.requiredNumber("sample_time", positive(), "s");
  } else if (ss.has("sample_time")) {
    ss.failValue("sample_time", "absent when domain = continuous (the loop period is used) [s]");
  }
  StateSpaceControllerSpec& spec = c.state_space;
  spec.name = c.name;
  spec.system = StateSpace(A, B, C, D, ts);
  spec.input_scale = ss.vector("input_scale", 3, Eigen::Vector3d::Ones(), "-");
  spec.output_scale = ss.number("output_scale", anyNumber(), "-", 1.0);
  spec.prewarp_rad_s = ss.number("prewarp_rad_s", nonNegative(), "rad/s", 0.0);
  if (domain == "discrete" && spec.prewarp_rad_s != 0.0) {
    ss.failValue("prewarp_rad_s", "0 when domain = discrete (nothing is discretized) [rad/s]");
  }
  return c;
}

ControllerConfig loadControllerConfig(const std::string& path) {
  return parseControllerConfig(loadYamlFile(path), path);
}

}  // namespace active_yoke
