#include "active_yoke/core/identify/sim_experiment.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {

void checkLimits(const PlantMeasurement& m, const IdentExperimentSpec& s) {
  auto stop = [&](const char* what, double v, double limit, const char* unit) {
    std::ostringstream os;
    os << "identification stopped at t = " << m.t << " s: " << what << " = " << v << " " << unit << " exceeds "
       << limit << " " << unit;
    throw std::runtime_error(os.str());
  };
  if (!(std::abs(m.theta_y) <= s.theta_max)) stop("|theta_y|", m.theta_y, s.theta_max, "rad");
  if (!(std::abs(m.omega_y) <= s.omega_max)) stop("|omega_y|", m.omega_y, s.omega_max, "rad/s");
  if (!(std::abs(m.omega_m) <= s.omega_max)) stop("|omega_m|", m.omega_m, s.omega_max, "rad/s");
}

double clamp(double v, double limit) { return std::max(-limit, std::min(limit, v)); }

}  // namespace

PlantSimConfig withBlockedFixture(PlantSimConfig truth) {
  truth.fixture_stiffness = 1e7;
  truth.fixture_damping = 2.0 * std::sqrt(1e7 * truth.plant.Jy);
  return truth;
}

SetupRecording runSimExperiment(const PlantSimConfig& truth, IdentSetup setup, const IdentExperimentSpec& spec) {
  if (spec.realizations < 1 || spec.periods < 1) throw std::invalid_argument("identify: realizations and periods must be >= 1");
  if (!(spec.torque_limit > 0.0)) throw std::invalid_argument("identify: torque_limit must be > 0 [N.m]");
  if (setup == IdentSetup::kBlocked && !(truth.fixture_stiffness > 0.0)) {
    throw std::invalid_argument("identify: the blocked set-up needs the fixture (fixture_stiffness > 0)");
  }
  MultisineSpec ms = spec.multisine;
  ms.rate_hz = truth.rate_hz;
  YokePlantSim plant(truth, PilotModel{});
  const bool free = setup == IdentSetup::kFree;
  const double T = 1.0 / truth.rate_hz;
  // Motor-rate estimate for the hold: first-order filtered difference of theta_m, 2 ms.
  const double alpha = 1.0 - std::exp(-T / 0.002);
  double w_filt = 0.0, last_theta_m = plant.measure().theta_m;

  SetupRecording rec;
  rec.setup = setup;
  for (int r = 0; r < spec.realizations; ++r) {
    ms.seed = spec.multisine.seed + static_cast<std::uint64_t>(r);
    const Multisine sig = designMultisine(ms);
    if (r == 0) {
      rec.bins = sig.bins;
      rec.samples_per_period = sig.samples_per_period;
    }
    PeriodicRecord pr;
    const std::size_t len = static_cast<std::size_t>(sig.samples_per_period) * static_cast<std::size_t>(spec.periods);
    pr.r.reserve(len);
    pr.u.reserve(len);
    pr.y.assign(free ? 3 : 2, {});
    for (auto& y : pr.y) y.reserve(len);
    for (std::size_t i = 0; i < len; ++i) {
      const PlantMeasurement m = plant.measure();
      checkLimits(m, spec);
      w_filt += alpha * ((m.theta_m - last_theta_m) / T - w_filt);
      last_theta_m = m.theta_m;
      const double r_i = sig.at(i);
      const double u = clamp(free ? r_i - spec.hold_kp * m.theta_y - spec.hold_kv * w_filt : r_i, spec.torque_limit);
      plant.command(u);
      pr.r.push_back(r_i);
      pr.u.push_back(u);
      if (free) {
        pr.y[0].push_back(m.theta_y);
        pr.y[1].push_back(m.theta_m);
        pr.y[2].push_back(m.torque_measured);
      } else {
        pr.y[0].push_back(m.theta_m);
        pr.y[1].push_back(m.torque_measured);
      }
      plant.advance();
    }
    rec.realizations.push_back(std::move(pr));
  }
  if (!free) {
    // Let the last multisine ring down for 0.5 s, then the ramp.
    for (int i = 0; i < static_cast<int>(0.5 * truth.rate_hz); ++i) {
      checkLimits(plant.measure(), spec);
      plant.command(0.0);
      plant.advance();
    }
    const std::vector<double> ramp = triangleRamp(truth.rate_hz, spec.ramp_amplitude, spec.ramp_time, spec.ramp_cycles);
    for (double u0 : ramp) {
      const PlantMeasurement m = plant.measure();
      checkLimits(m, spec);
      const double u = clamp(u0, spec.torque_limit);
      plant.command(u);
      rec.ramp_u.push_back(u);
      rec.ramp_c_mes.push_back(m.torque_measured);
      rec.ramp_theta_m.push_back(m.theta_m);
      plant.advance();
    }
  }
  return rec;
}

}  // namespace active_yoke
