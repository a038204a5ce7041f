#include "active_yoke/core/config/plant_overlay.h"

#include <yaml-cpp/yaml.h>

#include "config_reader.h"

namespace active_yoke {

using namespace config_detail;

YokeConfig applyPlantOverlay(const YokeConfig& yoke, const std::string& path, std::string* summary) {
  const YAML::Node root = loadYamlFile(path);
  const Section top(root, path, "", {"plant", "intervals", "verdict"});
  const Section p = top.child("plant", {"k", "f", "Jm", "Jy", "coulomb_friction", "torque_offset", "motor_kt"});
  YokeConfig c = yoke;
  std::string changed;
  auto take = [&](const char* key, const Bound& bound, const char* unit, double& field) {
    if (!p.has(key)) return;
    const double v = p.number(key, bound, unit, field);
    changed += std::string(changed.empty() ? "" : ", ") + key + " " + formatNumber(v) + " (configured " +
               formatNumber(field) + ")";
    field = v;
  };
  take("k", positive(), "N.m/rad", c.plant.k);
  take("f", nonNegative(), "N.m.s/rad", c.plant.f);
  take("Jm", positive(), "kg.m^2", c.plant.Jm);
  take("Jy", positive(), "kg.m^2", c.plant.Jy);
  take("motor_kt", positive(), "N.m/A", c.motor_kt);
  p.number("coulomb_friction", nonNegative(), "N.m", 0.0);
  p.number("torque_offset", anyNumber(), "N.m", 0.0);
  if (c.compensate_yoke) {
    const std::string why = " kg.m^2 of the yoke config: must be > the overlay's plant.Jy = " + formatNumber(c.plant.Jy) +
                            " kg.m^2 with admittance.compensate_yoke: true (the yoke's own inertia is the least the "
                            "pilot can feel)";
    if (!(c.admittance_limits.Ja_min > c.plant.Jy)) {
      top.fail("admittance_limits.Ja_min = " + formatNumber(c.admittance_limits.Ja_min) + why);
    }
    if (!(c.admittance.Ja > c.plant.Jy)) top.fail("admittance.Ja = " + formatNumber(c.admittance.Ja) + why);
  }
  if (summary) *summary = "plant overlay " + path + ": " + (changed.empty() ? std::string("no plant key") : changed);
  return c;
}

}  // namespace active_yoke
