// The uncertain closed yoke loop (plant + inner controller + Yref + command delay) of the paper's eq. (3):
// Jy + Jp = Jy (1 + dJp), Ja = Ja0 (1 + dJa), in continuous time (LFT form) and in exact discrete time.
#pragma once

#include <complex>

#include <Eigen/Dense>

#include "active_yoke/core/control/admittance_model.h"
#include "active_yoke/core/robust/controller_model.h"
#include "active_yoke/core/lti/state_space.h"
#include "active_yoke/core/model/yoke_plant.h"

namespace active_yoke {

enum class LoopDomain { kContinuous, kDiscrete };

struct YokeLoopSpec {
  YokePlantParams plant;            // nominal plant (Jy is the nominal yoke + pilot inertia) [SI]
  AdmittanceParams admittance;      // Ja here is the nominal Ja0 [kg.m^2], Da [N.m.s/rad], Ka [N.m/rad]
  InnerControllerModel controller;  // the inner law, realized by controller_model.h
  double sample_time = 1e-3;        // loop period T [s], > 0
  int command_delay = 1;            // d: command from sample k acts from k + d [samples], >= 0
  double pilot_Kp = 0.0;            // fixed pilot stiffness attached to the yoke [N.m/rad], >= 0
  double pilot_Dp = 0.0;            // fixed pilot damping attached to the yoke [N.m.s/rad], >= 0
  bool use_admittance = true;       // false: Yref = 0 (minimal admittance; dJa then has no effect)
  // Continuous domain only: model the sample-and-hold as e^{-sT/2} and the d-sample delay as e^{-s d T},
  // each by its own first-order Pade (1 - s tau/2)/(1 + s tau/2), both in the command path.
  bool model_hold = true;
  bool model_delay = true;
  // Yoke compensation of the outer loop (admittance.compensate_yoke, docs/robustness.md): admittance.Ja is then
  // the FELT inertia, and Yref runs with the internal Ja_int = Ja - compensation_Jy (the part of Ja the yoke's
  // own inertia, outside the torque sensor, does not already provide), its output theta + compensation_lead *
  // omega (the friction f (omega_y - omega_m) = (f/k) dC_mes/dt that the sensor does not see). 0 = off.
  double compensation_Jy = 0.0;    // [kg.m^2], >= 0, < admittance.Ja
  double compensation_lead = 0.0;  // [s], >= 0
  // Internal (what the admittance model runs) for a felt Ja [kg.m^2].
  double internalJa(double felt_Ja) const { return felt_Ja - compensation_Jy; }
};

// Throws std::invalid_argument naming the field on a bad spec.
void validate(const YokeLoopSpec& spec);

// The spec with yoke compensation on (compensation_Jy = plant.Jy, compensation_lead = f / k, as the control law
// runs it with admittance.compensate_yoke) or off (both 0). Call it before shifting plant.Jy by a pilot: the
// compensation removes the yoke's inertia, not the hand's.
YokeLoopSpec withYokeCompensation(YokeLoopSpec spec, bool on);

// Velocity lag a [s] of the inner position loop: theta_y / theta_ref = T(s) = T(0) (1 - a s + O(s^2)), by the
// runtime's servoVelocityLag(LowFrequencyGains) on the continuous law (the plant only enters at O(s^2)). For the
// PD of eq. (2) a = Kv / Kp. The compensation lead adds it to f / k, as YokeControlLaw does.
double servoVelocityLag(const YokePlantParams& plant, const InnerControllerModel& controller);

// Continuous closed loop, states: plant (theta_y, theta_m, omega_y, omega_m), controller, Yref
// (theta_ref, omega_ref; absent when use_admittance is false), hold Pade, delay Pade.
// A(dJp, dJa) = A_nom + U diag(p1 - p10, p2 - p20) V^T with p1 = 1/(Jy (1 + dJp)), p2 = 1/Ja_int where
// Ja_int = Ja0 (1 + dJa) - compensation_Jy (dJa is on the felt Ja0; without compensation felt = internal):
// p2 = p20 / (1 + rho_a dJa), rho_a = Ja0 / Ja_int0. Each parameter enters one row (omega_y' resp. omega_ref'),
// so U, V are n x 2 (rank one per parameter).
struct ContinuousYokeLoop {
  Eigen::MatrixXd A_nom, U, V;  // n x n, n x 2, n x 2
  double p10 = 0.0, p20 = 0.0;  // 1/Jy [1/(kg.m^2)], 1/Ja_int0 [1/(kg.m^2)] (p20 = 0 without admittance)
  double rho_a = 1.0;           // Ja0 / Ja_int0: felt to internal relative variation [-]
  Eigen::VectorXd b_pilot;      // d x / d C_p divided by p1 (C_p enters omega_y' as p1 C_p)
  Eigen::RowVectorXd c_theta_y; // theta_y = c_theta_y x
  int n_plant = 4, n_ctrl = 0, n_yref = 0, n_hold = 0, n_delay = 0;
  // Precomputed for fast M(s): A_nom = T diag(lambda) T^-1, L = P0 V^T T, Rt = T^-1 U (used when T is
  // well conditioned; otherwise M(s) falls back to an LU solve).
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd L, Rt;
  bool use_modal = false;

  Eigen::MatrixXd A(double dJp, double dJa) const;
  // M(s) = -(I + P0 V^T (sI - A_nom)^-1 U), so that det(sI - A(d)) = 0 <=> det(I - M diag(dJp, dJa)) = 0
  // (robust.md sec. 1.3 with R = I: the parameters are the raw relative variations).
  Eigen::Matrix2cd M(std::complex<double> s) const;
  // C_p -> theta_y of the closed loop at (dJp, dJa).
  StateSpace pilotToYoke(double dJp, double dJa) const;
};
ContinuousYokeLoop buildContinuousLoop(const YokeLoopSpec& spec);

// Exact discrete closed loop: plant ZOH at T (re-discretized for each dJp), controller and Yref by Tustin
// (Yref re-discretized for each dJa), command delay z^-d; ordering as the runtime: theta_ref[k] from
// C_mes[k], C_m[k] from the sample-k measurements, applied during [k + d, k + d + 1).
// States: plant (4), controller, Yref (2), delay line (d). Storage is preallocated in the constructor.
class DiscreteYokeLoop {
 public:
  explicit DiscreteYokeLoop(const YokeLoopSpec& spec);

  // Closed-loop transition matrix at (dJp, dJa); the reference stays valid until the next call.
  const Eigen::MatrixXd& transition(double dJp, double dJa);
  double spectralRadius(double dJp, double dJa);
  // Eigenvalue of largest modulus at (dJp, dJa).
  std::complex<double> dominantEigenvalue(double dJp, double dJa);
  // C_p -> theta_y at (dJp, dJa) (C_p held over the period like the motor torque), discrete at T.
  StateSpace pilotToYoke(double dJp, double dJa);

  // Change the fixed pilot stiffness/damping [N.m/rad, N.m.s/rad] or the nominal admittance without
  // rebuilding the controller (invalidates the cached plant / Yref discretizations).
  void setPilot(double Kp, double Dp);
  void setAdmittance(const AdmittanceParams& admittance);

  int states() const { return n_; }
  const YokeLoopSpec& spec() const { return spec_; }

 private:
  void plantZoh(double dJp);
  void yrefTustin(double dJa);
  void eigenvaluesOfPhi();  // of the balanced Phi_, into eig_

  YokeLoopSpec spec_;
  int n_ = 0, nk_ = 0, ny_ = 0;
  StateSpace ctrl_;  // discrete controller
  double cached_dJp_ = 0.0, cached_dJa_ = 0.0;
  bool have_plant_ = false, have_yref_ = false;
  Eigen::Matrix4d Ap_;
  Eigen::Matrix<double, 4, 2> Bp_;  // columns: C_p, C_m
  Eigen::Matrix<double, 3, 4> Cp_;
  Eigen::Matrix2d Ay_;
  Eigen::Vector2d By_;
  Eigen::RowVector2d Cy_;
  double Dy_ = 0.0;
  Eigen::MatrixXd Phi_, balanced_;
  Eigen::EigenSolver<Eigen::MatrixXd> eig_;
};

}  // namespace active_yoke
