#include "active_yoke/core/identify/experiment.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {

double clamp(double v, double limit) { return std::max(-limit, std::min(limit, v)); }

std::uint64_t samplesOf(double seconds, double rate_hz) {
  return static_cast<std::uint64_t>(std::llround(std::max(0.0, seconds) * rate_hz));
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

const char* identifyPhaseName(IdentifyPhase p) {
  switch (p) {
    case IdentifyPhase::kWaitEnable: return "waiting for the drive enabled";
    case IdentifyPhase::kRest: return "rest (hand check)";
    case IdentifyPhase::kFree: return "free yoke";
    case IdentifyPhase::kFixture: return "waiting for the fixture";
    case IdentifyPhase::kFixtureSettle: return "fixture settling";
    case IdentifyPhase::kBlocked: return "blocked yoke";
    case IdentifyPhase::kRingDown: return "ring-down";
    case IdentifyPhase::kRamp: return "blocked ramp";
    case IdentifyPhase::kDone: return "done";
    case IdentifyPhase::kStopped: return "stopped";
  }
  return "?";
}

IdentifyExperiment::IdentifyExperiment(const IdentExperimentSpec& spec, const IdentifyScheduleOptions& options)
    : spec_(spec), opt_(options) {
  if (spec.realizations < 1 || spec.periods < 1)
    throw std::invalid_argument("identify: realizations and periods must be >= 1");
  if (!(spec.torque_limit > 0.0)) throw std::invalid_argument("identify: torque_limit must be > 0 [N.m]");
  if (!opt_.free_setup && !opt_.blocked_setup)
    throw std::invalid_argument("identify: at least one set-up (free or blocked) must run");
  if (!(opt_.rate_hz > 0.0) || !(opt_.hand_threshold > 0.0) || !(opt_.enable_timeout > 0.0))
    throw std::invalid_argument("identify: rate_hz, hand_threshold and enable_timeout must be > 0");
  MultisineSpec ms = spec.multisine;
  ms.rate_hz = opt_.rate_hz;
  for (int r = 0; r < spec.realizations; ++r) {
    ms.seed = spec.multisine.seed + static_cast<std::uint64_t>(r);
    signals_.push_back(designMultisine(ms));
  }
  if (opt_.blocked_setup)
    ramp_ = triangleRamp(opt_.rate_hz, spec.ramp_amplitude, spec.ramp_time, spec.ramp_cycles);
  alpha_ = 1.0 - std::exp(-1.0 / opt_.rate_hz / 0.002);  // the hold's motor-rate filter, 2 ms (sim_experiment)
  const std::size_t len = static_cast<std::size_t>(signals_[0].samples_per_period) * static_cast<std::size_t>(spec.periods);
  for (IdentSetup setup : {IdentSetup::kFree, IdentSetup::kBlocked}) {
    if ((setup == IdentSetup::kFree && !opt_.free_setup) || (setup == IdentSetup::kBlocked && !opt_.blocked_setup))
      continue;
    SetupRecording rec;
    rec.setup = setup;
    rec.bins = signals_[0].bins;
    rec.samples_per_period = signals_[0].samples_per_period;
    rec.realizations.resize(static_cast<std::size_t>(spec.realizations));
    for (PeriodicRecord& pr : rec.realizations) {
      pr.r.reserve(len);
      pr.u.reserve(len);
      pr.y.assign(setup == IdentSetup::kFree ? 3 : 2, {});
      for (auto& y : pr.y) y.reserve(len);
    }
    if (setup == IdentSetup::kBlocked) {
      rec.ramp_u.reserve(ramp_.size());
      rec.ramp_c_mes.reserve(ramp_.size());
      rec.ramp_theta_m.reserve(ramp_.size());
    }
    recordings_.push_back(std::move(rec));
  }
}

std::uint64_t IdentifyExperiment::samplesPlanned() const {
  const std::uint64_t block = static_cast<std::uint64_t>(spec_.realizations) *
                              static_cast<std::uint64_t>(signals_[0].samples_per_period) *
                              static_cast<std::uint64_t>(spec_.periods);
  std::uint64_t n = samplesOf(opt_.rest_time, opt_.rate_hz);
  if (opt_.free_setup) n += block;
  // The fixture: its settle on the hold, the sample that takes the news it is mounted (at the soonest), its settle.
  if (opt_.blocked_setup)
    n += 2 * samplesOf(opt_.settle_time, opt_.rate_hz) + 1 + block + samplesOf(0.5, opt_.rate_hz) + ramp_.size();
  return n;
}

bool IdentifyExperiment::fixtureRequested() const {
  return phase_ == IdentifyPhase::kFixture && in_phase_ >= samplesOf(opt_.settle_time, opt_.rate_hz);
}

void IdentifyExperiment::enter(IdentifyPhase p) {
  phase_ = p;
  in_phase_ = 0;
  realization_ = 0;
  index_ = 0;
}

void IdentifyExperiment::halt(const std::string& why) {
  if (finished()) return;
  stop_reason_ = "identification stopped in phase '" + std::string(identifyPhaseName(phase_)) + "' at cycle " +
                 std::to_string(run_) + " of the experiment: " + why;
  phase_ = IdentifyPhase::kStopped;
}

void IdentifyExperiment::stop(const std::string& why) { halt(why); }

bool IdentifyExperiment::checkLimits(const IdentifySample& s) {
  if (!std::isfinite(s.theta_y) || !std::isfinite(s.theta_m) || !std::isfinite(s.torque_measured) ||
      !std::isfinite(s.omega_y) || !std::isfinite(s.omega_m)) {
    halt("a non-finite sample");
    return false;
  }
  if (s.fault) {
    halt(s.fault_text.empty() ? std::string("the hardware reports a fault") : s.fault_text);
    return false;
  }
  if (phase_ != IdentifyPhase::kWaitEnable && !s.drive_enabled) {
    halt("the drive left the enabled state (a monitor trip, a drive fault or a disable)");
    return false;
  }
  const bool before_excitation = phase_ == IdentifyPhase::kWaitEnable || phase_ == IdentifyPhase::kRest;
  if (before_excitation && !(std::abs(s.torque_measured) <= opt_.hand_threshold)) {
    halt("the pilot's hand is on the yoke: |C_mes| = " + number(std::abs(s.torque_measured)) +
         " N.m is above the tare threshold " + number(opt_.hand_threshold) + " N.m (release the yoke, then start again)");
    return false;
  }
  auto limit = [&](const char* what, double v, double max, const char* unit) {
    if (std::abs(v) <= max) return true;
    halt(std::string(what) + " = " + number(v) + " " + unit + " exceeds " + number(max) + " " + unit);
    return false;
  };
  return limit("|theta_y|", s.theta_y, spec_.theta_max, "rad") && limit("|omega_y|", s.omega_y, spec_.omega_max, "rad/s") &&
         limit("|omega_m|", s.omega_m, spec_.omega_max, "rad/s");
}

double IdentifyExperiment::excite(const IdentifySample& s, bool free) {
  SetupRecording& rec = recordings_[free || !opt_.free_setup ? 0 : 1];
  PeriodicRecord& pr = rec.realizations[static_cast<std::size_t>(realization_)];
  const Multisine& sig = signals_[static_cast<std::size_t>(realization_)];
  const double r = sig.at(index_);
  const double u = clamp(free ? r - spec_.hold_kp * s.theta_y - spec_.hold_kv * w_filt_ : r, spec_.torque_limit);
  pr.r.push_back(r);
  pr.u.push_back(u);
  if (free) {
    pr.y[0].push_back(s.theta_y);
    pr.y[1].push_back(s.theta_m);
    pr.y[2].push_back(s.torque_measured);
  } else {
    pr.y[0].push_back(s.theta_m);
    pr.y[1].push_back(s.torque_measured);
  }
  const std::size_t len = static_cast<std::size_t>(sig.samples_per_period) * static_cast<std::size_t>(spec_.periods);
  if (++index_ == len) {
    index_ = 0;
    ++realization_;
  }
  return u;
}

double IdentifyExperiment::step(const IdentifySample& s) {
  if (finished()) return 0.0;
  if (!checkLimits(s)) return 0.0;
  // The hold's motor-rate estimate runs on every sample (its state carries over between phases).
  if (have_last_) w_filt_ += alpha_ * ((s.theta_m - last_theta_m_) * opt_.rate_hz - w_filt_);
  last_theta_m_ = s.theta_m;
  have_last_ = true;
  if (phase_ != IdentifyPhase::kWaitEnable) ++run_;
  const double hold = clamp(-spec_.hold_kp * s.theta_y - spec_.hold_kv * w_filt_, spec_.torque_limit);
  double u = 0.0;
  switch (phase_) {
    case IdentifyPhase::kWaitEnable:
      if (!s.drive_enabled) {
        if (++in_phase_ > samplesOf(opt_.enable_timeout, opt_.rate_hz))
          halt("the drive was not enabled within " + number(opt_.enable_timeout) +
               " s (is the monitor tripped, or the yoke held? hw/enable says why)");
        return 0.0;
      }
      enter(IdentifyPhase::kRest);
      ++run_;
      [[fallthrough]];
    case IdentifyPhase::kRest:
      // On the hold: a hand pushing the yoke shows in C_mes only against a motor that resists (a free motor on
      // the sensor's spring carries no static torque).
      if (++in_phase_ >= samplesOf(opt_.rest_time, opt_.rate_hz))
        enter(opt_.free_setup ? IdentifyPhase::kFree : IdentifyPhase::kFixture);
      return hold;
    case IdentifyPhase::kFree:
      u = excite(s, true);
      if (realization_ == spec_.realizations) {
        if (opt_.blocked_setup)
          enter(IdentifyPhase::kFixture);
        else
          enter(IdentifyPhase::kDone);
      }
      return u;
    case IdentifyPhase::kFixture:
      // The last multisine rings down on the hold; then the fixture is asked for, and the hold stays until it is on.
      ++in_phase_;
      if (fixture_mounted_ && in_phase_ > samplesOf(opt_.settle_time, opt_.rate_hz)) enter(IdentifyPhase::kFixtureSettle);
      return hold;
    case IdentifyPhase::kFixtureSettle:
      if (++in_phase_ >= samplesOf(opt_.settle_time, opt_.rate_hz)) enter(IdentifyPhase::kBlocked);
      return 0.0;
    case IdentifyPhase::kBlocked:
      u = excite(s, false);
      if (realization_ == spec_.realizations) enter(IdentifyPhase::kRingDown);
      return u;
    case IdentifyPhase::kRingDown:
      if (++in_phase_ >= samplesOf(0.5, opt_.rate_hz)) enter(IdentifyPhase::kRamp);
      return 0.0;
    case IdentifyPhase::kRamp: {
      SetupRecording& rec = recordings_.back();
      u = clamp(ramp_[index_], spec_.torque_limit);
      rec.ramp_u.push_back(u);
      rec.ramp_c_mes.push_back(s.torque_measured);
      rec.ramp_theta_m.push_back(s.theta_m);
      if (++index_ == ramp_.size()) enter(IdentifyPhase::kDone);
      return u;
    }
    case IdentifyPhase::kDone:
    case IdentifyPhase::kStopped:
      return 0.0;
  }
  return 0.0;
}

}  // namespace active_yoke
