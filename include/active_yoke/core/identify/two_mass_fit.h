// Parametric fit of the two-mass spring model of eq. (1) to measured frequency responses (issue 19), with Ceres
// Solver (weighted nonlinear least squares) and its covariance (95 % intervals).
//
// The model is the sampled plant the loop sees: the continuous eq. (1) under a zero-order hold at T, exactly
// (lti/discretizeZoh), with the command delay z^-d, from the COMMANDED motor torque u: the drive applies
// gain * u, gain = kt_true / kt_configured (the torque constant the drive assumes may be wrong). Two nuisance
// dampings to ground on the motor, one per set-up, absorb the best linear approximation of Coulomb friction
// (Bussgang: for a Gaussian-like motor speed, -Fc sgn(w) = -kappa w + a part uncorrelated with the excitation,
// kappa = Fc sqrt(2/pi) / sigma_w, which differs between the set-ups since sigma_w does).
//   free yoke:    (theta_y, theta_m, C_mes = k (theta_y - theta_m)) / u, eq. (1) with -b_free w_m on the motor
//   blocked yoke: theta_y = 0 (fixture): Jm theta_m'' = -k theta_m - (f + b_blocked) w_m + gain u,
//                 (theta_m, C_mes = -k theta_m) / u. The blocked set-up sees k and Jm directly; f and b_blocked
//                 only as a sum (so b_blocked is fitted only together with free-yoke data, else held at 0).
#pragma once

#include <array>
#include <complex>
#include <string>
#include <vector>

namespace active_yoke {

enum class IdentSetup { kFree, kBlocked };
enum class IdentOutput { kThetaY = 0, kThetaM = 1, kTorque = 2 };

// The fitted parameters, in this order everywhere (covariance rows, interval rows).
struct TwoMassParams {
  double k = 800.0;        // torque-sensor stiffness [N.m/rad]
  double f = 2.5;          // damping between motor and yoke [N.m.s/rad]
  double Jm = 0.16;        // motor inertia at the gear output [kg.m^2]
  double Jy = 0.03;        // yoke inertia [kg.m^2]
  double gain = 1.0;       // applied / commanded motor torque = kt_true / kt_configured [-]
  double b_free = 0.0;     // nuisance: motor-to-ground damping, free set-up [N.m.s/rad]
  double b_blocked = 0.0;  // nuisance: the same, blocked set-up [N.m.s/rad]
  static constexpr int kCount = 7;
  std::array<double, kCount> array() const { return {k, f, Jm, Jy, gain, b_free, b_blocked}; }
  static TwoMassParams fromArray(const std::array<double, kCount>& a);
  static const char* name(int i);  // "k", "f", "Jm", "Jy", "gain", "b_free", "b_blocked"
};

// The sampled model's response y / u at omega [rad/s] (exp(j omega T) on the unit circle) for one output of
// one set-up; sample_time T > 0 [s], delay d >= 0 [samples]. Throws std::invalid_argument on non-physical
// parameters (k, Jm, Jy, gain <= 0, f, b < 0) or theta_y of the blocked set-up.
std::complex<double> twoMassResponse(const TwoMassParams& p, IdentSetup setup, IdentOutput output, double omega,
                                     double sample_time, int delay);

// Measured response of one output of one set-up at lines omega [rad/s], with the standard deviation of each.
struct FrfData {
  IdentSetup setup = IdentSetup::kFree;
  IdentOutput output = IdentOutput::kThetaY;
  std::vector<double> omega;                   // [rad/s]
  std::vector<std::complex<double>> G;         // [output unit / N.m]
  std::vector<double> sigma;                   // > 0, same unit as G
};

struct TwoMassFit {
  TwoMassParams params;
  std::array<double, TwoMassParams::kCount> std_dev{};        // 0 for a parameter held fixed
  std::array<std::array<double, 2>, TwoMassParams::kCount> interval95{};  // [low, high]
  std::array<bool, TwoMassParams::kCount> fitted{};           // false: held at its initial value
  // Set by identifyPlant: the model-error part of std_dev (the set-ups' disagreement), 0 from fitTwoMass.
  std::array<double, TwoMassParams::kCount> model_error{};
  double chi2 = 0.0;                 // sum of squared weighted residuals
  int residuals = 0;
  int dof = 0;                       // residuals - fitted parameters
  double reduced_chi2 = 0.0;         // chi2 / dof: about 1 when sigma is right and the model fits
  bool converged = false;
  bool covariance_ok = false;
  std::string report;                // Ceres' brief report
};

struct TwoMassFitOptions {
  double sample_time = 1e-3;         // [s]
  int delay = 1;                     // command delay [samples]
  int max_iterations = 100;
  // Scale the covariance by the reduced chi-square (the textbook estimate s^2 (J^T J)^-1): keeps the intervals
  // honest when sigma underestimates the true error (model error, correlated noise). Never scaled below 1.
  bool scale_by_reduced_chi2 = true;
};

// Weighted least squares on Re and Im of (model - G) / sigma over all data sets; starts from `initial` (the
// configured plant is a good start), positivity by bounds. b_free is fitted only with free-yoke data, b_blocked
// only with both set-ups, Jy only with free-yoke data (blocked alone: f is f + b_blocked); others held. Throws std::invalid_argument on empty
// or inconsistent data.
TwoMassFit fitTwoMass(const std::vector<FrfData>& data, const TwoMassParams& initial, const TwoMassFitOptions& options);

}  // namespace active_yoke
