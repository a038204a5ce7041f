#include "active_yoke/core/sim/yoke_plant_sim.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "active_yoke/core/lti/discretization.h"

namespace active_yoke {
namespace {

void require(bool ok, const char* field, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream os;
  os << field << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

// Keeps the delay line (d + 1 doubles) and a sub-stepped period (substeps ZOH evaluations) reasonable.
constexpr int kMaxCommandDelay = 100000;
constexpr int kMaxSubsteps = 1000000;

const PlantSimConfig& validated(const PlantSimConfig& c) {
  validate(c.plant);
  require(std::isfinite(c.rate_hz) && c.rate_hz > 0.0, "rate_hz", c.rate_hz, "a finite rate > 0 [Hz]");
  require(c.command_delay >= 0 && c.command_delay <= kMaxCommandDelay, "command_delay", c.command_delay,
          "an integer in [0, 100000] [samples]");
  require(c.substeps >= 1 && c.substeps <= kMaxSubsteps, "substeps", c.substeps, "an integer in [1, 1000000] [-]");
  require(std::isfinite(c.motor_kt) && c.motor_kt > 0.0, "motor_kt", c.motor_kt, "a finite number > 0 [N.m/A]");
  require(std::isfinite(c.coulomb_friction) && c.coulomb_friction >= 0.0, "coulomb_friction", c.coulomb_friction,
          "a finite number >= 0 [N.m]");
  require(std::isfinite(c.coulomb_velocity) && c.coulomb_velocity > 0.0, "coulomb_velocity", c.coulomb_velocity,
          "a finite number > 0 [rad/s]");
  require(std::isfinite(c.true_motor_kt) && c.true_motor_kt >= 0.0, "true_motor_kt", c.true_motor_kt,
          "0 (= motor_kt) or a finite number > 0 [N.m/A]");
  require(std::isfinite(c.fixture_stiffness) && c.fixture_stiffness >= 0.0, "fixture_stiffness", c.fixture_stiffness,
          "a finite number >= 0 [N.m/rad] (0 = free yoke)");
  require(std::isfinite(c.fixture_damping) && c.fixture_damping >= 0.0, "fixture_damping", c.fixture_damping,
          "a finite number >= 0 [N.m.s/rad]");
  return c;
}

bool sameImpedance(const PilotImpedance& a, const PilotImpedance& b) {
  return a.Jp == b.Jp && a.Dp == b.Dp && a.Kp == b.Kp;
}

}  // namespace

YokePlantSim::YokePlantSim(const PlantSimConfig& config, const PilotModel& pilot)
    : config_(validated(config)),
      pilot_(pilot),
      sensors_(config.sensors),
      T_(1.0 / config.rate_hz),
      delay_line_(static_cast<std::size_t>(config.command_delay) + 1, 0.0) {
  cached_imp_ = pilot_.impedance.at(0.0);
  discretizeFor(cached_imp_, T_, Ad_, Bd_);
}

double YokePlantSim::time() const { return static_cast<double>(k_) * T_; }

double YokePlantSim::motorCurrent(double motor_torque) const {
  return motor_torque / (config_.plant.gear_ratio * config_.motor_kt);
}

PlantMeasurement YokePlantSim::measure() {
  using namespace plant_index;
  PlantMeasurement m;
  m.cycle = k_;
  m.t = time();
  m.x_true = x_;
  m.theta_y = sensors_.thetaY(x_(kThetaY));
  m.theta_m = sensors_.thetaM(x_(kThetaM));
  m.torque_measured = sensors_.torque(config_.plant.k * (x_(kThetaY) - x_(kThetaM)));
  m.omega_y = x_(kOmegaY);
  m.omega_m = x_(kOmegaM);
  m.torque_applied = torqueApplied();
  m.motor_current = motorCurrent(m.torque_applied);
  m.pilot_torque = pilot_.torque.at(m.t);
  return m;
}

void YokePlantSim::command(double motor_torque) {
  const double u = std::isfinite(motor_torque) ? motor_torque : 0.0;
  const std::size_t size = delay_line_.size();
  delay_line_[(delay_head_ + static_cast<std::size_t>(config_.command_delay)) % size] = u;
  last_command_ = u;
}

void YokePlantSim::advance() {
  const double t0 = time();
  Eigen::Vector2d u;
  u(plant_index::kPilotTorque) = pilot_.torque.at(t0) + config_.fixture_stiffness * fixture_anchor_;
  u(plant_index::kMotorTorque) = delay_line_[delay_head_];
  if (config_.true_motor_kt > 0.0) u(plant_index::kMotorTorque) *= config_.true_motor_kt / config_.motor_kt;
  if (config_.coulomb_friction > 0.0) {
    u(plant_index::kMotorTorque) -=
        config_.coulomb_friction * std::tanh(x_(plant_index::kOmegaM) / config_.coulomb_velocity);
  }

  if (!pilot_.impedance.changesWithin(t0, t0 + T_)) {
    const PilotImpedance imp = pilot_.impedance.at(t0);
    if (!sameImpedance(imp, cached_imp_)) {
      discretizeFor(imp, T_, Ad_, Bd_);
      cached_imp_ = imp;
    }
    x_ = Ad_ * x_ + Bd_ * u;
  } else {
    const double dt = T_ / config_.substeps;
    Eigen::Matrix4d Ad;
    Eigen::Matrix<double, 4, 2> Bd;
    for (int i = 0; i < config_.substeps; ++i) {
      discretizeFor(pilot_.impedance.at(t0 + (i + 0.5) * dt), dt, Ad, Bd);
      x_ = Ad * x_ + Bd * u;
    }
  }

  // The slot just used becomes the one for period k + d + 1; it holds the latest command until replaced.
  delay_line_[delay_head_] = last_command_;
  delay_head_ = (delay_head_ + 1) % delay_line_.size();
  ++k_;
}

void YokePlantSim::setState(const Eigen::Vector4d& x) {
  if (!x.allFinite()) throw std::invalid_argument("YokePlantSim::setState: the state must be finite");
  x_ = x;
}

void YokePlantSim::setPilot(const PilotModel& pilot) {
  pilot_ = pilot;
  cached_imp_ = pilot_.impedance.at(time());
  discretizeFor(cached_imp_, T_, Ad_, Bd_);
}

void YokePlantSim::setFixture(double stiffness, double damping) {
  if (!(std::isfinite(stiffness) && stiffness >= 0.0) || !(std::isfinite(damping) && damping >= 0.0))
    throw std::invalid_argument("YokePlantSim::setFixture: stiffness and damping must be finite and >= 0");
  config_.fixture_stiffness = stiffness;
  config_.fixture_damping = damping;
  fixture_anchor_ = stiffness > 0.0 ? x_(plant_index::kThetaY) : 0.0;
  cached_imp_ = pilot_.impedance.at(time());
  discretizeFor(cached_imp_, T_, Ad_, Bd_);
}

void YokePlantSim::discretizeFor(const PilotImpedance& imp, double dt, Eigen::Matrix4d& Ad,
                                 Eigen::Matrix<double, 4, 2>& Bd) const {
  PilotImpedance with_fixture = imp;
  with_fixture.Kp += config_.fixture_stiffness;
  with_fixture.Dp += config_.fixture_damping;
  const StateSpace d = discretizeZoh(yokePlantModel(config_.plant, with_fixture), dt);
  Ad = d.A;
  Bd = d.B;
}

}  // namespace active_yoke
