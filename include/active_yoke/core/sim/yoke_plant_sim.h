// The physical side of one yoke in simulation: plant + pilot + sensors + command delay + current model.
// Used by the simulator (with a control law) and by the mock hardware node (commands come from ROS).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "active_yoke/core/model/pilot_model.h"
#include "active_yoke/core/sim/sensor_model.h"
#include "active_yoke/core/model/yoke_plant.h"

namespace active_yoke {

struct PlantSimConfig {
  YokePlantParams plant;
  double rate_hz = 1000.0;    // loop rate [Hz]
  int command_delay = 1;      // d: the command computed from sample k acts from sample k + d [samples], >= 0
  int substeps = 10;          // ZOH sub-steps per period while the pilot impedance changes, >= 1
  double motor_kt = 0.1;      // motor torque constant, motor side [N.m/A]; current = C_m / (n kt)
  SensorModelSpec sensors;
  // Sim-only truths the configured model (eq. (1)) does not hold, for identification (issue 19); the defaults
  // leave the plant exactly linear. Coulomb friction on the motor side, -Fc tanh(w_m / coulomb_velocity), taken
  // at the period start and held over it (the smoothing keeps that explicit term stable near standstill:
  // coulomb_velocity > Fc T / Jm).
  double coulomb_friction = 0.0;   // Fc [N.m], >= 0
  double coulomb_velocity = 0.002; // smoothing speed of the friction's sign [rad/s], > 0
  // A drive whose true torque constant differs from motor_kt: the current is computed with motor_kt, the torque
  // is n true_motor_kt i, i.e. the command times true_motor_kt / motor_kt. 0 = motor_kt.
  double true_motor_kt = 0.0;      // [N.m/A], motor side; 0 or > 0
  // The blocked-yoke fixture: a spring and damper from the yoke to the frame at theta = 0 (0 = free yoke).
  double fixture_stiffness = 0.0;  // [N.m/rad], >= 0; e.g. 1e7 holds theta_y within 1e-6 rad at 10 N.m
  double fixture_damping = 0.0;    // [N.m.s/rad], >= 0
};

// What the sensors report at sample k, plus the truth for logging.
struct PlantMeasurement {
  std::uint64_t cycle = 0;
  double t = 0.0;                // [s]
  double theta_y = 0.0;          // measured [rad]
  double theta_m = 0.0;          // measured [rad]
  double torque_measured = 0.0;  // measured C_mes [N.m]
  double omega_y = 0.0;          // true yoke rate [rad/s]
  double omega_m = 0.0;          // true motor rate [rad/s]
  double torque_applied = 0.0;   // motor torque acting during the coming period [N.m]
  double motor_current = 0.0;    // torque_applied / (n kt) [A]
  double pilot_torque = 0.0;     // pilot's intended torque at t [N.m]
  Eigen::Vector4d x_true = Eigen::Vector4d::Zero();  // (theta_y, theta_m, omega_y, omega_m)
};

class YokePlantSim {
 public:
  // Throws std::invalid_argument naming the field on a bad configuration.
  YokePlantSim(const PlantSimConfig& config, const PilotModel& pilot);

  // Sensors at the current sample k (call once per cycle; noise advances per call). torque_applied is the
  // command that will act during [k, k + 1) as known now: with d >= 1 that is the one sent at k - d; with
  // d = 0 it is only decided by the command() that follows, so measure() reports the held previous one.
  PlantMeasurement measure();
  // The command computed from sample k; it acts during [k + d, k + d + 1). A non-finite command is
  // replaced by 0 (the caller flags it). A cycle without command() holds the latest command, like a drive.
  void command(double motor_torque);
  // Integrates the plant exactly (ZOH) over one period to sample k + 1 with u = (C_p(t_k), C_m) held over
  // the period: the pilot torque is sampled at the period start, as a ZOH of the pilot's intent. Sub-steps
  // (config.substeps, impedance at each sub-step midpoint) when the pilot impedance changes within the
  // period; those periods re-discretize and allocate. Allocation-free while the pilot impedance is constant
  // (the ZOH of the last constant impedance is cached; a new constant value is discretized once).
  void advance();
  // The motor torque advance() would apply now, over [k, k + 1) [N.m].
  double torqueApplied() const { return delay_line_[delay_head_]; }

  void setState(const Eigen::Vector4d& x);
  const Eigen::Vector4d& state() const { return x_; }
  std::uint64_t cycle() const { return k_; }
  double time() const;
  double samplePeriod() const { return T_; }
  const PlantSimConfig& config() const { return config_; }
  double motorCurrent(double motor_torque) const;  // C_m / (n kt) [A]
  // Replaces the pilot (e.g. the mock hardware's scenario parameter).
  void setPilot(const PilotModel& pilot);
  // Mounts (stiffness > 0) or removes (0) the blocked-yoke fixture from the next period on, clamping the yoke
  // where it is now, as a real fixture does (issue 19: the identify node's blocked set-up after the free one).
  // Re-discretizes once (allocates: a set-up change, not a loop operation). Throws on a negative or non-finite value.
  void setFixture(double stiffness, double damping);

 private:
  void discretizeFor(const PilotImpedance& imp, double dt, Eigen::Matrix4d& Ad, Eigen::Matrix<double, 4, 2>& Bd) const;

  PlantSimConfig config_;
  PilotModel pilot_;
  SensorModel sensors_;
  double T_;
  std::uint64_t k_ = 0;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  std::vector<double> delay_line_;  // pending commands, size d + 1
  std::size_t delay_head_ = 0;       // slot of the command acting over [k, k + 1)
  double last_command_ = 0.0;        // latest command(), held when a cycle sends none [N.m]
  double fixture_anchor_ = 0.0;      // the yoke angle the fixture clamps [rad] (0 for a fixture from the config)
  // Cached ZOH for the impedance of the last full period.
  PilotImpedance cached_imp_{-1.0, -1.0, -1.0};
  Eigen::Matrix4d Ad_ = Eigen::Matrix4d::Identity();
  Eigen::Matrix<double, 4, 2> Bd_ = Eigen::Matrix<double, 4, 2>::Zero();
};

}  // namespace active_yoke
