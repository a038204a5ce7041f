// Uses the installed active_yoke core as a downstream package would: loads the installed config/yoke.yaml with the
// config library (yaml-cpp behind it) and steps the admittance model Yref = 1/(Ja s^2 + Da s + Ka) to the steady state
// of a torque step, which must be C/Ka (the closed form). Exits non-zero, with the reason, when anything differs.
#include <cmath>
#include <cstdio>
#include <exception>

#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/control/admittance_model.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: use_core <installed share/active_yoke/config/yoke.yaml>\n");
    return 2;
  }
  try {
    const active_yoke::YokeConfig yoke = active_yoke::loadYokeConfig(argv[1]);
    if (yoke.plant.gear_ratio != 100.0 || yoke.rate_hz != 1000.0) {
      std::fprintf(stderr, "unexpected config: gear_ratio %g (100 expected), rate_hz %g (1000 expected)\n",
                   yoke.plant.gear_ratio, yoke.rate_hz);
      return 1;
    }
    const active_yoke::AdmittanceParams params{0.5, 2.0, 4.0};  // Ja [kg.m^2], Da [N.m.s/rad], Ka [N.m/rad]
    active_yoke::AdmittanceModel model(yoke.samplePeriod(), params);
    const double torque = 2.0;  // [N.m]
    for (int k = 0; k < 20000; ++k) model.step(torque);  // 20 s, many time constants (Ja/Da = 0.25 s)
    const double expected = torque / params.Ka;           // [rad]
    if (std::abs(model.theta() - expected) > 1e-6) {
      std::fprintf(stderr, "admittance steady state %.9f rad, expected C/Ka = %.9f rad\n", model.theta(), expected);
      return 1;
    }
    std::printf("use_core: gear_ratio %g, rate %g Hz, admittance steady state %.6f rad = C/Ka\n",
                yoke.plant.gear_ratio, yoke.rate_hz, model.theta());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "use_core: %s\n", e.what());
    return 1;
  }
}
