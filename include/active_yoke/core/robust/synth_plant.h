// Generalized plant of the structured H-infinity design (paper sec. 4, robust.md sec. 3):
// w = theta_ref, z1 = W1 e, z2 = W2 C_m, y = (e = theta_ref - theta_y, theta_m, C_mes), u = C_m,
// with the command delay and the sample-and-hold modelled by first-order Pade approximations.
#pragma once

#include <Eigen/Dense>

#include "active_yoke/core/lti/state_space.h"
#include "active_yoke/core/model/yoke_plant.h"

namespace active_yoke {

// Weights of the mixed-sensitivity problem. Defaults: the paper's wn = 35 rad/s and 900 rad/s roll-off
// corner; zeta, eps, w2_gain and w2_high are not printed in the paper and are our choices.
struct SynthWeights {
  double wn = 35.0;          // W1^-1 = (s^2 + 2 zeta wn s)/(s^2 + 2 zeta wn s + wn^2): bandwidth [rad/s]
  double zeta = 0.7;         // damping of the W1^-1 template (peak of |S| allowed) [-]
  double eps = 0.035;        // W1 integrator moved to s = -eps so the weight is stable [rad/s], < wn
  double w2_corner = 900.0;  // roll-off corner of W2 = w2_gain (1 + s/w2_corner)^2/(1 + s/w2_high)^2 [rad/s]
  double w2_gain = 2e-3;     // low-frequency |W2| on KS = T_{r->C_m}: 1/w2_gain is the allowed |KS| [rad/N.m]
  double w2_high = 9e4;      // far poles making W2 proper [rad/s], > w2_corner
};
// Throws std::invalid_argument naming the field, value and allowed range.
void validate(const SynthWeights& w);

// W1 = (s^2 + 2 zeta wn s + wn^2)/((s + eps)(s + 2 zeta wn)), 1 input, 1 output, 2 states.
StateSpace weightW1(const SynthWeights& w);
// W2 = w2_gain (1 + s/w2_corner)^2/(1 + s/w2_high)^2, 2 states.
StateSpace weightW2(const SynthWeights& w);
// First-order Pade of e^{-s tau}: (1 - s tau/2)/(1 + s tau/2) = A -2/tau, B 2/tau, C 2, D -1 (tau > 0 [s]).
StateSpace padeDelay(double tau);

// Plant (theta_y, theta_m, omega_y, omega_m) driven by C_m through the hold Pade (T/2) and the delay Pade
// (d T), outputs y = (theta_y, theta_m, C_mes). States: plant (4), hold (1 if T > 0), delay (1 if d > 0).
// Input: C_m as commanded by the controller. No pilot torque input.
StateSpace delayedPlant(const YokePlantParams& plant, double sample_time, int delay_samples);

// P = [[P11, P12], [P21, P22]] with inputs (w, u) and outputs (z1, z2, y1, y2, y3); D22 = 0.
struct GeneralizedPlant {
  StateSpace P;
  int nw = 1, nu = 1, nz = 2, ny = 3;
  int n_loop = 0;  // the first n_loop states are the delayed plant; the weight states follow (never fed back)
};
GeneralizedPlant buildGeneralizedPlant(const YokePlantParams& plant, const SynthWeights& weights,
                                       double sample_time, int delay_samples);

// Lower LFT F_l(P, K) with u = K y: T_zw, states (P states, K states). Throws std::invalid_argument on
// inconsistent sizes or when D22 != 0.
StateSpace closeLoop(const GeneralizedPlant& gp, const StateSpace& K);

// Closed-loop A of the delayed plant with K (no weights): its eigenvalues decide nominal stability.
Eigen::MatrixXd loopMatrix(const StateSpace& delayed_plant, const StateSpace& K);

// Exact sampled nominal loop: plant ZOH at T, command delay z^-d, controller K discretized by Tustin at T
// (if continuous) - the ordering of the runtime (C_m[k] from the sample-k measurements, applied during
// [k + d, k + d + 1)). Returns the closed-loop transition matrix.
Eigen::MatrixXd sampledLoopMatrix(const YokePlantParams& plant, const StateSpace& K, double sample_time,
                                  int delay_samples);

double spectralAbscissa(const Eigen::MatrixXd& A);  // max Re(lambda) [1/s]
double spectralRadius(const Eigen::MatrixXd& A);    // max |lambda| [-]

// Observable canonical 2nd-order controller: A = [[-a1, 1], [-a0, 0]], C = [1, 0]; B 2x3 and D 1x3 free.
// K(s) = (B.row(0) s + B.row(1))/(s^2 + a1 s + a0) + D.
StateSpace canonicalController(double a0, double a1, const Eigen::Matrix<double, 2, 3>& B,
                               const Eigen::RowVector3d& D);

}  // namespace active_yoke
