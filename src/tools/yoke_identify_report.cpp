#include "yoke_identify_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace active_yoke {
namespace fs = std::filesystem;
namespace {

const char* channelName(IdentOutput o) {
  static const char* names[] = {"theta_y", "theta_m", "c_mes"};
  return names[static_cast<int>(o)];
}

std::ofstream openOut(const std::string& path) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write " + path);
  return o;
}

void writeFrf(const std::string& path, const SetupResult& sr, const IdentifiedPlant& id, double T, int delay) {
  std::ofstream o = openOut(path);
  o << "omega,channel,re,im,sigma,noise_sigma,coherence,model_re,model_im\n";
  for (std::size_t c = 0; c < sr.outputs.size(); ++c) {
    const ChannelFrf& ch = sr.frf.channels[c];
    for (std::size_t l = 0; l < sr.frf.omega.size(); ++l) {
      const auto m = twoMassResponse(id.dynamic.params, sr.setup, sr.outputs[c], sr.frf.omega[l], T, delay);
      o << sr.frf.omega[l] << ',' << channelName(sr.outputs[c]) << ',' << ch.G[l].real() << ',' << ch.G[l].imag()
        << ',' << ch.sigma[l] << ',' << ch.noise_sigma[l] << ',' << ch.coherence[l] << ',' << m.real() << ','
        << m.imag() << '\n';
    }
  }
}

void writeValidation(const std::string& path, const SetupResult& sr, double rate_hz) {
  std::ofstream o = openOut(path);
  o << "t,u";
  for (auto out : sr.outputs) o << ',' << channelName(out) << ',' << channelName(out) << "_model";
  o << '\n';
  for (std::size_t i = 0; i < sr.validation_u.size(); ++i) {
    o << i / rate_hz << ',' << sr.validation_u[i];
    for (std::size_t c = 0; c < sr.outputs.size(); ++c)
      o << ',' << sr.validation_measured[c][i] << ',' << sr.validation_predicted[c][i];
    o << '\n';
  }
}

}  // namespace

std::vector<std::pair<std::string, ControllerConfig>> loadControllerDirectory(const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<std::pair<std::string, ControllerConfig>> controllers;
  for (const auto& f : files) controllers.emplace_back(f.filename().string(), loadControllerConfig(f.string()));
  return controllers;
}

std::string identifiedSummary(const IdentifiedPlant& id) {
  char text[640];
  std::snprintf(text, sizeof text,
                "k %.1f [%.1f, %.1f]  f %.3f [%.3f, %.3f]  Jm %.4f [%.4f, %.4f]  Jy %.5f [%.5f, %.5f]  Coulomb %.3f "
                "[%.3f, %.3f] N.m  offset %.3f [%.3f, %.3f] N.m  kt %.4f [%.4f, %.4f] N.m/A",
                id.k.value, id.k.low, id.k.high, id.f.value, id.f.low, id.f.high, id.Jm.value, id.Jm.low, id.Jm.high,
                id.Jy.value, id.Jy.low, id.Jy.high, id.coulomb_friction.value, id.coulomb_friction.low,
                id.coulomb_friction.high, id.torque_offset.value, id.torque_offset.low, id.torque_offset.high,
                id.motor_kt.value, id.motor_kt.low, id.motor_kt.high);
  return text;
}

void writeIdentifyReport(const std::string& dir, const YokeConfig& yoke, const IdentifiedPlant& id,
                         const RobustnessVerdict& verdict, const IdentifyReportInfo& info) {
  fs::create_directories(dir);
  const double T = 1.0 / yoke.rate_hz;
  {
    std::ofstream o = openOut(dir + "/plant.yaml");
    o.precision(6);
    o << "# Identified by " << info.producer << " (issue 19, docs/identification.md) from config " << info.config_file
      << "\n# " << info.run_note << "\n"
      << "# A plant overlay: the suite loads its plant: keys over config/yoke.yaml's (plant_overlay:=THIS_FILE).\n";
    o << "plant:\n"
      << "  k: " << id.k.value << "                # [N.m/rad]\n"
      << "  f: " << id.f.value << "                # [N.m.s/rad]\n"
      << "  Jm: " << id.Jm.value << "               # [kg.m^2]\n"
      << "  Jy: " << id.Jy.value << "               # [kg.m^2]\n"
      // A frictionless yoke's estimate scatters around 0 and may come out a hair below it; the overlay (and the
      // plant schema) take only a physical friction, so the file holds the estimate clipped at 0 (its interval
      // keeps the raw one).
      << "  coulomb_friction: " << std::max(0.0, id.coulomb_friction.value) << " # motor side [N.m]\n"
      << "  torque_offset: " << id.torque_offset.value << "    # torque sensor [N.m]\n"
      << "  motor_kt: " << id.motor_kt.value << "         # motor side [N.m/A]\n";
    auto iv = [&](const char* key, const Estimate& e) { o << "  " << key << ": [" << e.low << ", " << e.high << "]\n"; };
    o << "intervals:           # 95 %\n";
    iv("k", id.k);
    iv("f", id.f);
    iv("Jm", id.Jm);
    iv("Jy", id.Jy);
    iv("coulomb_friction", id.coulomb_friction);
    iv("torque_offset", id.torque_offset);
    iv("motor_kt", id.motor_kt);
    o << "verdict: |\n";
    for (const std::string& l : verdict.lines) o << "  " << l << "\n";
  }
  for (const SetupResult& sr : id.setups) {
    const std::string name = sr.setup == IdentSetup::kFree ? "free" : "blocked";
    writeFrf(dir + "/frf_" + name + ".csv", sr, id, T, yoke.command_delay);
    writeValidation(dir + "/validation_" + name + ".csv", sr, yoke.rate_hz);
  }
  std::ofstream o = openOut(dir + "/report.txt");
  o << info.producer << ": " << info.yoke << ", " << info.run_note << ", identified in " << info.identify_seconds << " s\n";
  o << "identified: " << identifiedSummary(id) << "\n";
  o << "fit: " << id.dynamic.report << "\nreduced chi2 " << id.dynamic.reduced_chi2 << "\n";
  for (const auto& sr : id.setups) {
    o << (sr.setup == IdentSetup::kFree ? "free" : "blocked") << " validation fit %:";
    for (double f : sr.fit_percent) o << ' ' << f;
    o << "  VAF %:";
    for (double f : sr.vaf) o << ' ' << f;
    o << '\n';
  }
  for (const auto& cv : verdict.controllers) {
    o << "controller " << cv.file << ": safe Ja (configured plant) " << cv.safe_Ja_configured << ", identified "
      << cv.safe_Ja_nominal << ", worst over the box " << cv.safe_Ja_worst << " kg.m^2";
    if (std::isfinite(cv.safe_Ja_configured))
      o << "; mu margin at the start-up impedance " << cv.mu_margin_configured << " configured, "
        << cv.mu_margin_identified << " identified, " << cv.mu_margin_worst << " worst over the box; clench modes "
        << "over the box " << cv.clench_low_hz << "-" << cv.clench_high_hz << " Hz ("
        << (cv.band_covers ? "inside" : "OUTSIDE") << " the detector band)";
    o << "\n";
  }
  for (const auto& c : verdict.couplings) {
    o << "coupled pair, " << c.mode << " mode: " << c.gain << " " << c.value << " N.m/rad ("
      << (c.value_safe ? "safe" : "NOT SAFE") << " over the box); largest safe " << c.largest_configured
      << " on the configured plant, " << c.largest_worst << " over the box\n";
  }
  o << "felt inertia error of the compensation over Jy's interval: [" << verdict.felt_inertia_error_low << ", "
    << verdict.felt_inertia_error_high << "] kg.m^2\n";
  o << "robustness re-check: " << verdict.seconds << " s wall, " << verdict.cpu_seconds << " s CPU ("
    << verdict.cpu_seconds_controllers << " s the controllers' checks, the rest the coupled pair)\n";
  o << "verdict:\n";
  for (const auto& l : verdict.lines) o << "  " << l << '\n';
}

bool plotIdentifyReport(const std::string& package_dir, const std::string& dir) {
  const std::string script = package_dir + "/scripts/plot_identify.py";
  if (!fs::exists(script)) return false;
  const std::string cmd = "python3 '" + script + "' '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "warning: %s failed (no matplotlib?)\n", cmd.c_str());
    return false;
  }
  return true;
}

}  // namespace active_yoke
