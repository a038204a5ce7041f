#include "yoke_identify_verdict.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <future>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <chrono>
#include <ctime>

#include "active_yoke/core/robust/coupled_pair_stability.h"
#include "active_yoke/core/robust/instability_modes.h"
#include "active_yoke/core/robust/margin.h"
#include "active_yoke/core/robust/safe_impedance.h"

namespace active_yoke {
namespace {

double cpuSeconds(clockid_t clock = CLOCK_PROCESS_CPUTIME_ID) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string num(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

double level(const Estimate& e, int i, int levels) {
  return e.low + (e.high - e.low) * static_cast<double>(i) / static_cast<double>(levels - 1);
}

}  // namespace

std::vector<YokePlantParams> identifiedBoxPlants(const YokePlantParams& base, const IdentifiedPlant& id, int levels) {
  if (levels < 2) throw std::invalid_argument("identifiedBoxPlants: levels must be >= 2");
  YokePlantParams nominal = base;
  nominal.k = id.k.value;
  nominal.f = id.f.value;
  nominal.Jm = id.Jm.value;
  nominal.Jy = id.Jy.value;
  std::vector<YokePlantParams> plants{nominal};
  for (int a = 0; a < levels; ++a)
    for (int b = 0; b < levels; ++b)
      for (int c = 0; c < levels; ++c)
        for (int d = 0; d < levels; ++d) {
          YokePlantParams p = nominal;
          p.k = std::max(1e-6, level(id.k, a, levels));
          p.f = std::max(0.0, level(id.f, b, levels));
          p.Jm = std::max(1e-9, level(id.Jm, c, levels));
          p.Jy = std::max(1e-9, level(id.Jy, d, levels));
          plants.push_back(p);
        }
  return plants;
}

std::string resynthesisCommand(const std::string& plant_file, const std::string& out, double ja_limit_target) {
  // The shipped hinf.yaml's design (its provenance header): the felt objective, margin 0.53 at Ja0 1 and 0.1, seed 1,
  // 4 random starts from the PD; its Ja-limit target 0.0405 kg.m^2 is admittance_limits.Ja_min / margin_factor less
  // 3 %, so that the live check accepts the whole configured range.
  return "yoke_analysis synth --objective felt --plant-overlay " + plant_file + " --margin-target 0.53 " +
         "--ja-limit-target " + num(ja_limit_target, 3) + " --seed 1 --starts 4 --name hinf_identified --out " + out;
}

RobustnessVerdict checkIdentifiedPlant(const YokeConfig& configured, const IdentifiedPlant& id,
                                       const std::vector<std::pair<std::string, ControllerConfig>>& controllers,
                                       const VerdictOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpuSeconds();
  RobustnessVerdict v;
  // The identified plant first, then the 16 corners of its 95 % box of (k, f, Jm, Jy).
  const std::vector<YokePlantParams> box = identifiedBoxPlants(configured.plant, id);
  const YokePlantParams& nominal = box.front();
  const double Da = configured.admittance.Da, Ka = configured.admittance.Ka;
  // The coupled pair (below) shares nothing with the per-controller checks: with options.parallel it runs on a
  // second thread meanwhile (the two take ~1.6 s and ~2.2 s CPU on this machine: docs/performance.md).
  auto checkPair = [&]() {
    std::vector<CouplingVerdict> couplings;
    // The coupled pair, the identified yoke on the pilot's side, the configured one on the copilot's, both with the
    // pair controller at the start-up impedance. The largest safe gain of each mode by bisection (as the coupling
    // guard searches it) on the configured pair, on the identified plant, then only on the corners where that one is
    // not safe (the smallest over the box is the identified plant's unless a corner refuses it).
    const ControllerConfig* pair_controller = nullptr;
    ControllerConfig loaded_pair;
    if (options.check_pair) {
      if (!options.pair_controller_file.empty()) {
        loaded_pair = loadControllerConfig(options.pair_controller_file);
        pair_controller = &loaded_pair;
      } else {
        for (const auto& fc : controllers)
          if (fc.second.name == "pd") pair_controller = &fc.second;
      }
    }
    if (pair_controller) {
      CoupledPairSpec spec;
      spec.pilot = safeImpedanceLoop(configured, *pair_controller);  // the yoke config's start-up Ja, Da, Ka
      spec.copilot = spec.pilot;
      spec.rate_filter_hz = options.pair_rate_filter_hz;
      spec.max_coupling_delay = options.max_coupling_delay;
      CoupledPairStability on_configured(spec, configured.pilot_envelope);
      std::vector<CoupledPairStability> on_box;
      for (const YokePlantParams& p : box) {
        CoupledPairSpec s = spec;
        s.pilot.plant = p;
        on_box.emplace_back(s, configured.pilot_envelope);
      }
      const CouplingGains& g = options.coupling_gains;
      const auto& ranges = couplingGainRanges();
      using Family = std::function<LinearCoupling(double)>;
      struct Mode {
        const char* mode;
        const char* gain;
        double value, s_max;
        std::vector<Family> directions;  // every one must be safe (priority: either yoke may follow)
      };
      const std::vector<Mode> modes{
          {"rigid", "sync_stiffness", g.sync_stiffness, ranges[0].max,
           {[&](double x) { return rigidLinearCoupling(x, g.sync_damping); }}},
          {"spring", "Kc", g.Kc, ranges[2].max, {[&](double x) { return springLinearCoupling(x, g.Dc); }}},
          {"priority", "follow_stiffness", g.follow_stiffness, ranges[4].max,
           {[](double x) { return followerLinearCoupling(true, x); },
            [](double x) { return followerLinearCoupling(false, x); }}}};
      for (const Mode& m : modes) {
        auto safeAt = [&](CoupledPairStability& c, double x) {
          for (const Family& f : m.directions)
            if (!c.safe(f(x))) return false;
          return true;
        };
        auto largest = [&](CoupledPairStability& c, double hi) {  // as CoupledPairStability::largestSafe
          if (!safeAt(c, 0.0)) return -1.0;
          if (safeAt(c, hi)) return hi;
          double lo = 0.0;
          while (hi - lo > 2e-3 * std::max(hi, 1e-6)) {
            const double mid = 0.5 * (lo + hi);
            (safeAt(c, mid) ? lo : hi) = mid;
          }
          return lo;
        };
        CouplingVerdict cv;
        cv.mode = m.mode;
        cv.gain = m.gain;
        cv.value = m.value;
        cv.largest_configured = largest(on_configured, m.s_max);
        cv.largest_worst = largest(on_box.front(), m.s_max);
        for (std::size_t i = 1; i < on_box.size() && cv.largest_worst >= 0.0; ++i)
          if (!safeAt(on_box[i], cv.largest_worst)) cv.largest_worst = largest(on_box[i], cv.largest_worst);
        cv.value_safe = cv.largest_worst >= 0.0 && m.value <= cv.largest_worst;
        cv.limit_holds = cv.largest_configured < 0.0 || cv.largest_worst >= cv.largest_configured / 1.02;
        couplings.push_back(cv);
      }
    }
    return couplings;
  };
  std::future<std::vector<CouplingVerdict>> pair_result;
  if (options.parallel) pair_result = std::async(std::launch::async, checkPair);
  const double c0_thread = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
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
    for (std::size_t i = 1; i < box.size(); ++i) cv.safe_Ja_worst = std::max(cv.safe_Ja_worst, safeJa(box[i]));
    cv.start_up_safe = configured.admittance.Ja >= cv.safe_Ja_worst;
    cv.limit_holds = cv.safe_Ja_worst <= 1.02 * cv.safe_Ja_configured;
    if (std::isfinite(cv.safe_Ja_configured)) {
      auto margin = [](const YokeLoopSpec& s) {
        try {
          const MarginResult m = continuousMargin(s);
          return m.nominal_stable ? m.margin : 0.0;
        } catch (const std::invalid_argument&) {
          return 0.0;
        }
      };
      cv.mu_margin_configured = margin(configured_loop);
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
      cv.mu_margin_worst = std::numeric_limits<double>::infinity();
      bool any_mode = false;
      for (std::size_t i = 0; i < box.size(); ++i) {
        YokeLoopSpec loop = configured_loop;
        loop.plant = box[i];
        const double r = margin(loop);
        if (i == 0) cv.mu_margin_identified = r;
        cv.mu_margin_worst = std::min(cv.mu_margin_worst, r);
        try {
          const ClenchModes m = clenchModes(loop, e);
          if (m.any_oscillatory) {
            cv.clench_low_hz = any_mode ? std::min(cv.clench_low_hz, m.lowest.hz) : m.lowest.hz;
            cv.clench_high_hz = any_mode ? std::max(cv.clench_high_hz, m.highest.hz) : m.highest.hz;
            any_mode = true;
          }
          if (m.non_oscillatory > 0) cv.band_covers = false;
        } catch (const std::invalid_argument&) {
        }
      }
      if (any_mode && (cv.clench_low_hz < configured.safety.oscillation.band_low_hz ||
                       cv.clench_high_hz > configured.safety.oscillation.band_high_hz))
        cv.band_covers = false;
    }
    v.controllers.push_back(cv);
  }

  v.cpu_seconds_controllers = cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - c0_thread;
  v.couplings = options.parallel ? pair_result.get() : checkPair();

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
      const std::size_t slash = options.plant_file.find_last_of('/');
      const std::string dir = slash == std::string::npos ? std::string() : options.plant_file.substr(0, slash + 1);
      findings.push_back("controller " + cv.file + " is not safe on this yoke (no Ja up to admittance_limits.Ja_max is "
                         "robustly stable over the 95 % box): re-synthesize: " +
                         resynthesisCommand(options.plant_file, dir + "hinf_identified.yaml",
                                            0.97 * configured.admittance_limits.Ja_min /
                                                configured.pilot_envelope.margin_factor) +
                         ", then run the suite with plant_overlay:=" + options.plant_file +
                         " and that controller (docs/identification.md)");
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
    if (!std::isfinite(cv.safe_Ja_configured) || cv.mu_margin_configured <= 0.0 || cv.mu_margin_worst > 0.0) continue;
    findings.push_back("controller " + cv.file + ": at the start-up impedance (Ja = " + num(configured.admittance.Ja) +
                       " kg.m^2, Da = " + num(Da) + ", Ka = " + num(Ka) + ") the loop is unstable on part of the "
                       "identified 95 % box (mu margin 0; " + num(cv.mu_margin_configured, 3) +
                       " on the configured plant)");
  }
  for (const CouplingVerdict& c : v.couplings) {
    if (!c.value_safe) {
      findings.push_back("coupled pair, " + c.mode + " mode: the coupling node's " + c.gain + " = " + num(c.value) +
                         " N.m/rad is not safe with this yoke (" +
                         (c.largest_worst < 0.0 ? std::string("no value is safe over the 95 % box")
                                                : "the largest safe " + c.gain + " over the 95 % box is " +
                                                      num(c.largest_worst) + " N.m/rad: set " + c.gain + " <= " +
                                                      num(c.largest_worst)) +
                         ")");
    } else if (!c.limit_holds) {
      findings.push_back("coupled pair, " + c.mode + " mode: the coupling guard, judging on the configured plant, "
                         "accepts " + c.gain + " up to " + num(c.largest_configured) + " N.m/rad; with this yoke "
                         "only " + num(std::max(0.0, c.largest_worst)) + " N.m/rad is safe over the 95 % box: keep " +
                         c.gain + " <= " + num(std::max(0.0, c.largest_worst)) + " or load the identified overlay");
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
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  v.cpu_seconds = cpuSeconds() - c0;
  if (v.all_hold) {
    v.lines.push_back("the shipped admittance_limits hold: the configured plant lies inside every identified 95 % "
                      "interval and, for every shipped controller, the safe Ja over the whole box is within 2 % of "
                      "what the safe-impedance check computes on the configured plant; the clench modes over the box "
                      "lie in the detector's band" +
                      std::string(v.couplings.empty() ? "" : "; the coupled pair's start-up gains are safe and the "
                                                             "coupling guard's limits hold over the box"));
  } else {
    v.lines.push_back("the shipped limits do not all hold on this yoke:");
    for (const std::string& f : findings) v.lines.push_back(f);
  }
  // Without the blocked set-up (setups:=free) the motor side is seen only through the free yoke's resonance and
  // level, where Jm and the torque gain trade against each other, and no second set-up measures the model error
  // (identify_running.test: Jm and motor_kt both +7.5 %, their ratio right, their intervals missing the truth).
  bool blocked = false;
  for (const auto& setup : id.setups) blocked = blocked || setup.setup == IdentSetup::kBlocked;
  if (!blocked)
    v.lines.push_back("note: the free yoke only (no blocked set-up): k, f and Jy are measured; Jm and motor_kt are "
                      "seen only together (their ratio), with intervals that hold no model error: run setups:=both "
                      "(the fixture and the ramp) before acting on a line about Jm or motor_kt");
  return v;
}

}  // namespace active_yoke
