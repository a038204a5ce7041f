#include "yoke_identify_verdict.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "active_yoke/core/robust/instability_modes.h"
#include "active_yoke/core/robust/margin.h"
#include "active_yoke/core/robust/safe_impedance.h"

namespace active_yoke {
namespace {

std::string num(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

}  // namespace

RobustnessVerdict checkIdentifiedPlant(const YokeConfig& configured, const IdentifiedPlant& id,
                                       const std::vector<std::pair<std::string, ControllerConfig>>& controllers) {
  RobustnessVerdict v;
  YokePlantParams nominal = configured.plant;
  nominal.k = id.k.value;
  nominal.f = id.f.value;
  nominal.Jm = id.Jm.value;
  nominal.Jy = id.Jy.value;
  // The 16 corners of the 95 % box of (k, f, Jm, Jy), clipped to physical values.
  std::vector<YokePlantParams> corners;
  for (int m = 0; m < 16; ++m) {
    YokePlantParams p = nominal;
    p.k = std::max(1e-6, (m & 1) ? id.k.high : id.k.low);
    p.f = std::max(0.0, (m & 2) ? id.f.high : id.f.low);
    p.Jm = std::max(1e-9, (m & 4) ? id.Jm.high : id.Jm.low);
    p.Jy = std::max(1e-9, (m & 8) ? id.Jy.high : id.Jy.low);
    corners.push_back(p);
  }
  const double Da = configured.admittance.Da, Ka = configured.admittance.Ka;
  for (const auto& [file, controller] : controllers) {
    ControllerVerdict cv;
    cv.controller = controller.name;
    cv.file = file;
    // The loop as the suite runs it: compensation from the CONFIGURED plant, the plant from the identification.
    const YokeLoopSpec configured_loop = safeImpedanceLoop(configured, controller);
    auto safeJa = [&](const YokePlantParams& plant) {
      YokeLoopSpec s = configured_loop;
      s.plant = plant;
      try {
        return SafeImpedanceCheck(s, configured.pilot_envelope, configured.admittance_limits, controller.name)
            .smallestSafeJa(Da, Ka);
      } catch (const std::invalid_argument&) {
        return std::numeric_limits<double>::infinity();
      }
    };
    cv.safe_Ja_configured = safeJa(configured.plant);
    cv.safe_Ja_nominal = safeJa(nominal);
    cv.safe_Ja_worst = cv.safe_Ja_nominal;
    for (const YokePlantParams& c : corners) cv.safe_Ja_worst = std::max(cv.safe_Ja_worst, safeJa(c));
    cv.start_up_safe = configured.admittance.Ja >= cv.safe_Ja_worst;
    cv.limit_holds = cv.safe_Ja_worst <= 1.02 * cv.safe_Ja_configured;
    if (std::isfinite(cv.safe_Ja_configured)) {
      YokeLoopSpec identified_loop = configured_loop;
      identified_loop.plant = nominal;
      auto margin = [](const YokeLoopSpec& s) {
        const MarginResult m = continuousMargin(s);
        return m.nominal_stable ? m.margin : 0.0;
      };
      cv.mu_margin_configured = margin(configured_loop);
      cv.mu_margin_identified = margin(identified_loop);
      // The detector band against the clench modes the identified yoke has (test_detector_band's set: Ja from
      // Ja_min to 0.2, a clenched arm of 100-400 N.m/rad, the envelope's arm inertia and damping).
      ClenchEnvelope e;
      e.Ja_lo = configured.admittance_limits.Ja_min;
      e.Ja_hi = std::max(0.2, e.Ja_lo);
      e.Kp_lo = 100.0;
      e.Kp_hi = 400.0;
      e.Jp_hi = configured.pilot_envelope.Jp_max;
      e.Dp_lo = configured.pilot_envelope.Dp_min;
      e.Dp_hi = configured.pilot_envelope.Dp_max;
      e.points = 3;
      try {
        const ClenchModes m = clenchModes(identified_loop, e);
        if (m.any_oscillatory) {
          cv.clench_low_hz = m.lowest.hz;
          cv.clench_high_hz = m.highest.hz;
          cv.band_covers = m.lowest.hz >= configured.safety.oscillation.band_low_hz &&
                           m.highest.hz <= configured.safety.oscillation.band_high_hz;
        }
        if (m.non_oscillatory > 0) cv.band_covers = false;
      } catch (const std::invalid_argument&) {
      }
    }
    v.controllers.push_back(cv);
  }

  // The felt inertia: with compensation the loop removes the configured Jy, the yoke has the true one.
  if (configured.compensate_yoke) {
    v.felt_inertia_error_low = id.Jy.low - configured.plant.Jy;
    v.felt_inertia_error_high = id.Jy.high - configured.plant.Jy;
  }

  std::vector<std::string> findings;
  auto outside = [&](const char* key, double configured_value, const Estimate& e, const char* unit) {
    if (configured_value < e.low || configured_value > e.high) {
      findings.push_back(std::string("plant.") + key + " = " + num(configured_value) + " " + unit +
                         " is outside its identified 95 % interval [" + num(e.low) + ", " + num(e.high) + "] (" +
                         num(e.value) + "): set plant." + key + ": " + num(e.value) + " (or load the overlay)");
    }
  };
  outside("k", configured.plant.k, id.k, "N.m/rad");
  outside("f", configured.plant.f, id.f, "N.m.s/rad");
  outside("Jm", configured.plant.Jm, id.Jm, "kg.m^2");
  outside("Jy", configured.plant.Jy, id.Jy, "kg.m^2");
  if (configured.motor_kt < id.motor_kt.low || configured.motor_kt > id.motor_kt.high) {
    findings.push_back("motor_kt = " + num(configured.motor_kt) + " N.m/A is outside its identified interval [" +
                       num(id.motor_kt.low) + ", " + num(id.motor_kt.high) + "]: the drive's torques are off by " +
                       num(100.0 * (id.motor_kt.value / configured.motor_kt - 1.0), 3) + " %");
  }
  if (configured.compensate_yoke &&
      (v.felt_inertia_error_low > 0.0 || v.felt_inertia_error_high < 0.0)) {
    const double worst = std::abs(v.felt_inertia_error_low) > std::abs(v.felt_inertia_error_high) ? v.felt_inertia_error_low
                                                                                                 : v.felt_inertia_error_high;
    findings.push_back("felt inertia: the compensation removes Jy = " + num(configured.plant.Jy) +
                       " kg.m^2, the yoke has " + num(id.Jy.value) + ": the pilot feels Ja " +
                       (worst > 0 ? "+ " : "- ") + num(std::abs(worst)) + " kg.m^2 (" +
                       num(100.0 * std::abs(worst) / configured.admittance_limits.Ja_min, 3) + " % at Ja_min = " +
                       num(configured.admittance_limits.Ja_min) + " kg.m^2)");
  }
  for (const ControllerVerdict& cv : v.controllers) {
    if (!std::isfinite(cv.safe_Ja_configured)) {
      continue;  // not safe on the configured plant either (e.g. hinf_paper.yaml, designed without compensation)
    }
    if (!std::isfinite(cv.safe_Ja_worst)) {
      findings.push_back("controller " + cv.file + " is not safe on this yoke (no Ja up to admittance_limits.Ja_max is "
                         "robustly stable over the 95 % box): re-synthesize (yoke_analysis synth with plant.yaml as "
                         "the plant)");
    } else if (!cv.limit_holds) {
      findings.push_back("controller " + cv.file + ": Ja_min rises to " +
                         num(cv.safe_Ja_worst / configured.pilot_envelope.margin_factor) + " kg.m^2 at Da = " + num(Da) +
                         ", Ka = " + num(Ka) + " (safe Ja with the x" + num(configured.pilot_envelope.margin_factor) +
                         " margin " + num(cv.safe_Ja_worst) + " kg.m^2, the check on the configured plant accepts " +
                         num(cv.safe_Ja_configured) + "): set admittance_limits.Ja_min >= " + num(cv.safe_Ja_worst) +
                         " kg.m^2 or load the identified overlay" +
                         (cv.start_up_safe ? "" : std::string("; the start-up admittance.Ja = ") + num(configured.admittance.Ja) +
                                                      " is below it"));
    }
  }
  for (const ControllerVerdict& cv : v.controllers) {
    if (cv.band_covers) continue;
    const OscillationDetectorConfig& band = configured.safety.oscillation;
    findings.push_back("controller " + cv.file + ": on the identified plant the clench modes lie at " +
                       num(cv.clench_low_hz) + "-" + num(cv.clench_high_hz) + " Hz, outside the instability "
                       "detector's band " + num(band.band_low_hz) + "-" + num(band.band_high_hz) +
                       " Hz: set safety.oscillation.band_low_hz <= " + num(std::min(band.band_low_hz, 0.9 * cv.clench_low_hz)) +
                       " and band_high_hz >= " + num(std::max(band.band_high_hz, 1.1 * cv.clench_high_hz)));
  }
  v.all_hold = findings.empty();
  if (v.all_hold) {
    v.lines.push_back("the shipped admittance_limits hold: the configured plant lies inside every identified 95 % "
                      "interval and, for every shipped controller, the safe Ja over the whole box is within 2 % of "
                      "what the safe-impedance check computes on the configured plant");
  } else {
    v.lines.push_back("the shipped limits do not all hold on this yoke:");
    for (const std::string& f : findings) v.lines.push_back(f);
  }
  return v;
}

}  // namespace active_yoke
