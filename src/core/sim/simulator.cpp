#include "active_yoke/core/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {

const SimulatorConfig& validated(const SimulatorConfig& c) {
  if (!(std::isfinite(c.divergence_bound_rad) && c.divergence_bound_rad > 0.0)) {
    std::ostringstream os;
    os << "divergence_bound_rad = " << c.divergence_bound_rad << ": must be a finite angle > 0 [rad]";
    throw std::invalid_argument(os.str());
  }
  if (std::isfinite(c.plant.rate_hz) && c.plant.rate_hz > 0.0) {
    const double T = 1.0 / c.plant.rate_hz;
    if (!(std::abs(c.control.sample_time - T) <= 1e-9 * T)) {
      std::ostringstream os;
      os << "control.sample_time = " << c.control.sample_time << ": must equal 1 / plant.rate_hz = " << T << " [s]";
      throw std::invalid_argument(os.str());
    }
  }  // a bad rate is reported by YokePlantSim
  return c;
}

}  // namespace

Simulator::Simulator(const SimulatorConfig& config, const PilotModel& pilot, std::unique_ptr<PositionController> inner,
                     const AdmittanceParams& admittance)
    : config_(validated(config)),
      plant_(config.plant, pilot),
      law_(std::move(inner), admittance, config.control) {
  restartControl();
}

void Simulator::restartControl() {
  const PlantMeasurement m = plant_.measure();
  law_.start(m.theta_y, m.theta_m, m.torque_measured);
}

SimSample Simulator::step() {
  const SimSample s = beginCycle();
  endCycle();
  return s;
}

void Simulator::cutDrive() {
  law_.stop();
  // Replaces this cycle's command, which has not acted yet when d >= 1; with d = 0 it acts now and the
  // sample already reports it, so it is left alone (the stopped law sends 0 from the next cycle).
  if (!drive_cut_ && config_.plant.command_delay >= 1) plant_.command(0.0);
  drive_cut_ = true;
}

void Simulator::endCycle() { plant_.advance(); }

SimSample Simulator::beginCycle() {
  const PlantMeasurement m = plant_.measure();
  ControlLawInput in;
  in.theta_y = m.theta_y;
  in.theta_m = m.theta_m;
  in.torque_measured = m.torque_measured;
  in.external_torque = external_.at(m.t);
  const ControlLawOutput out = law_.step(in);
  plant_.command(drive_cut_ ? 0.0 : out.torque_command);

  SimSample s;
  s.t = m.t;
  s.cycle = m.cycle;
  s.theta_y = m.theta_y;
  s.theta_m = m.theta_m;
  s.theta_ref = out.theta_ref;
  s.torque_measured = m.torque_measured;
  s.torque_command = out.torque_command;
  // Read after command(): with d = 0 this very command acts over the coming period.
  s.torque_applied = plant_.torqueApplied();
  s.motor_current = plant_.motorCurrent(s.torque_applied);
  s.pilot_torque = m.pilot_torque;
  s.saturated = out.saturated;
  s.omega_y = m.omega_y;
  return s;
}

std::vector<SimSample> Simulator::run(double duration) {
  if (!(std::isfinite(duration) && duration >= 0.0)) {
    std::ostringstream os;
    os << "Simulator::run: duration = " << duration << ": must be a finite time >= 0 [s]";
    throw std::invalid_argument(os.str());
  }
  const auto cycles = static_cast<std::size_t>(std::llround(duration * config_.plant.rate_hz));
  std::vector<SimSample> samples;
  samples.reserve(cycles);
  for (std::size_t i = 0; i < cycles; ++i) {
    samples.push_back(step());
    if (isDiverged(samples.back(), config_.divergence_bound_rad)) break;
  }
  return samples;
}

bool isDiverged(const SimSample& s, double bound) {
  const bool finite = std::isfinite(s.theta_y) && std::isfinite(s.theta_m) && std::isfinite(s.torque_measured) &&
                      std::isfinite(s.torque_command) && std::isfinite(s.theta_ref);
  return !finite || std::abs(s.theta_y) > bound;
}

SimSummary summarize(const std::vector<SimSample>& samples, double expected_final, double bound) {
  SimSummary r;
  if (samples.empty()) return r;
  for (const SimSample& s : samples) {
    r.diverged = r.diverged || isDiverged(s, bound);
    if (std::isfinite(s.theta_y)) r.peak_abs_theta_y = std::max(r.peak_abs_theta_y, std::abs(s.theta_y));
    if (std::isfinite(s.motor_current)) r.peak_abs_current = std::max(r.peak_abs_current, std::abs(s.motor_current));
  }

  const std::size_t n = samples.size();
  const std::size_t tail = std::max<std::size_t>(1, n / 20);
  double sum = 0.0;
  for (std::size_t i = n - tail; i < n; ++i) sum += samples[i].theta_y;
  r.final_theta_y = sum / static_cast<double>(tail);
  r.steady_state_error = std::isfinite(expected_final) ? r.final_theta_y - expected_final : 0.0;

  const double y0 = samples.front().theta_y;
  const double span = r.final_theta_y - y0;
  if (!(std::isfinite(span) && std::abs(span) > 1e-12)) return r;
  // Fraction of the way to the final value, so a negative step is handled like a positive one.
  auto fraction = [&](std::size_t i) { return (samples[i].theta_y - y0) / span; };
  auto crossing = [&](double level, std::size_t from, double* t) {
    for (std::size_t i = std::max<std::size_t>(from, 1); i < n; ++i) {
      const double a = fraction(i - 1), b = fraction(i);
      if (b >= level) {
        const double w = (b > a && a < level) ? (level - a) / (b - a) : 1.0;
        *t = samples[i - 1].t + w * (samples[i].t - samples[i - 1].t);
        return i;
      }
    }
    return n;
  };
  double t10 = 0.0, t90 = 0.0;
  const std::size_t i10 = crossing(0.1, 1, &t10);
  if (i10 >= n) return r;
  if (crossing(0.9, i10, &t90) >= n) return r;
  r.rise_time = t90 - t10;
  return r;
}

}  // namespace active_yoke
