// Weights file (config/synth_weights.yaml) and the controller file written for the runtime loader.
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "../config/config_reader.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/robust/synth.h"

namespace active_yoke {

SynthWeights loadSynthWeights(const std::string& path) {
  using namespace config_detail;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot read YAML: " + e.what());
  }
  const Section s(root, path, "", {"wn", "zeta", "eps", "w2_corner", "w2_gain", "w2_high"});
  SynthWeights w;
  w.wn = s.number("wn", positive(), "rad/s", w.wn);
  w.zeta = s.number("zeta", Bound{0.0, 10.0, true, false}, "-", w.zeta);
  w.eps = s.number("eps", Bound{0.0, w.wn, true, true}, "rad/s", w.eps);
  w.w2_corner = s.number("w2_corner", positive(), "rad/s", w.w2_corner);
  w.w2_gain = s.number("w2_gain", positive(), "rad/N.m", w.w2_gain);
  w.w2_high = s.number("w2_high", Bound{w.w2_corner, std::numeric_limits<double>::infinity(), true, false},
                       "rad/s", w.w2_high);
  return w;
}

namespace {
void writeMatrix(std::ostream& os, const char* key, const Eigen::MatrixXd& m) {
  os << "    " << key << ": [";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    os << (r ? ", [" : "[");
    for (Eigen::Index c = 0; c < m.cols(); ++c) os << (c ? ", " : "") << m(r, c);
    os << "]";
  }
  os << "]\n";
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (c == '\n') {
      q += "\\n";
      continue;
    }
    q += c;
  }
  return q + "\"";
}
}  // namespace

void writeControllerYaml(const SynthResult& r, const std::string& path, const std::string& provenance,
                         const std::string& name) {
  std::ostringstream os;
  os << std::setprecision(17);
  std::istringstream lines(provenance);
  for (std::string line; std::getline(lines, line);) os << "# " << line << "\n";
  os << std::setprecision(6);
  os << "# gamma = " << r.gamma << " at " << r.peak_frequency << " rad/s (PD start: " << r.gamma_pd
     << "); loop spectral abscissa " << r.spectral_abscissa << " 1/s; sampled loop spectral radius "
     << r.spectral_radius << " (" << (r.stable_discrete ? "stable" : "UNSTABLE") << ")\n";
  os << "# weights: wn " << r.weights.wn << " rad/s, zeta " << r.weights.zeta << ", eps " << r.weights.eps
     << " rad/s, w2_corner " << r.weights.w2_corner << " rad/s, w2_gain " << r.weights.w2_gain
     << " rad/N.m, w2_high " << r.weights.w2_high << " rad/s; rate " << r.options.rate_hz << " Hz, delay "
     << r.options.delay_samples << " samples, seed " << r.options.seed << ", starts " << r.options.starts << "\n";
  os << std::setprecision(17);
  os << "type: state_space\n";
  os << "name: " << name << "\n";
  os << "description: " << quoted(provenance) << "\n";
  os << "state_space:\n";
  os << "    domain: continuous\n";
  os << "    # inputs (theta_ref - theta_y [rad], theta_m [rad], C_mes [N.m]); output C_m [N.m]\n";
  writeMatrix(os, "A", r.A);
  writeMatrix(os, "B", r.B);
  writeMatrix(os, "C", r.C);
  writeMatrix(os, "D", r.D);
  std::ofstream f(path);
  if (!f) throw std::runtime_error("writeControllerYaml: cannot open " + path + " for writing");
  f << os.str();
  if (!f) throw std::runtime_error("writeControllerYaml: write to " + path + " failed");
}

}  // namespace active_yoke
