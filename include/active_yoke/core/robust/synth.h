// Structured H-infinity synthesis of the 2nd-order inner-loop controller (paper sec. 4): minimize
// gamma = ||[W1 S; W2 KS]||_inf over the observable canonical controller, subject to closed-loop stability.
// Off the real-time path (a run takes seconds).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "active_yoke/core/control/pd_controller.h"
#include "active_yoke/core/robust/synth_plant.h"
#include "active_yoke/core/lti/state_space.h"
#include "active_yoke/core/robust/peak_gain.h"
#include "active_yoke/core/model/yoke_plant.h"

namespace active_yoke {

struct SynthOptions {
  std::uint32_t seed = 1;       // std::mt19937 seed of the random starts [-]
  int starts = 8;               // random starts in addition to the PD start [-], >= 0
  int max_evals = 400;          // objective evaluations per local run [-], >= 10
  double rate_hz = 1000.0;      // loop rate [Hz]: hold T/2 and delay d T in the design model
  int delay_samples = 1;        // command delay d [samples], >= 0
  YokePlantParams plant;        // nominal plant (no pilot)
  PdGains pd;                   // start point (the PD law of eq. (2))
  double stability_margin = 1.0;  // required spectral abscissa <= -stability_margin of the loop [1/s], > 0
  int grid_points = 240;        // log frequency grid of the objective [-], >= 20
  double omega_min = 1e-1;      // [rad/s]
  double omega_max = 1e5;       // [rad/s]
  int refine_rounds = 4;        // re-solves: exact peak frequency added to the grid, or restart after a
                                // round that still improved gamma by > 1 % [-], >= 0
  double start_spread = 0.4;    // log-normal spread of the random starts around the PD [-], > 0
  double pole_max = 2e4;        // upper bound on a1 [rad/s] and on sqrt(a0) [rad/s]
  double xtol_rel = 1e-6;       // NLopt relative parameter tolerance [-]
};
// Throws std::invalid_argument naming the field, value and allowed range.
void validate(const SynthOptions& o);

struct SynthResult {
  // Continuous controller, inputs (theta_ref - theta_y, theta_m, C_mes), output C_m, observable form.
  Eigen::MatrixXd A, B, C, D;
  double a0 = 0.0, a1 = 0.0;          // denominator s^2 + a1 s + a0 [rad^2/s^2, rad/s]
  double gamma = 0.0;                 // ||T_zw||_inf, dense grid + golden-section peak refinement [-]
  double peak_frequency = 0.0;        // where [rad/s] (inf: the peak is sigma_max(D) at s -> inf)
  double gamma_grid = 0.0;            // the optimizer's objective on its grid [-]
  double gamma_pd = 0.0;              // ||T_zw||_inf of the PD start point [-]
  bool stable_continuous = false;     // loop (delayed plant + K) spectral abscissa < 0
  double spectral_abscissa = 0.0;     // [1/s]
  bool stable_discrete = false;       // sampled loop (ZOH, z^-d, Tustin K) spectral radius < 1
  double spectral_radius = 0.0;       // [-]
  int iterations = 0;                 // objective evaluations over all starts and rounds [-]
  std::vector<double> start_gammas;   // final gamma (exact) of each start, PD start first [-]
  int best_start = 0;                 // index into start_gammas
  double seconds = 0.0;               // wall-clock time of the synthesis [s] (informative only)
  SynthWeights weights;
  SynthOptions options;

  StateSpace controller() const { return StateSpace(A, B, C, D); }
};

// The PD law as a 2nd-order canonical controller (the filter pole -1/tau_v doubled, one copy cancelled).
StateSpace pdCanonicalController(const PdGains& pd);

SynthResult synthesize(const SynthWeights& weights, const SynthOptions& options);

// Evaluates a given controller against the same problem (gamma, stability continuous/discrete).
SynthResult evaluateController(const StateSpace& K, const SynthWeights& weights, const SynthOptions& options);

// config/synth_weights.yaml: keys wn, zeta, eps, w2_corner, w2_gain, w2_high (all optional, defaults as in
// SynthWeights). Throws ConfigError ("<path>: <key> = <value>: must be ...") on bad values or unknown keys.
SynthWeights loadSynthWeights(const std::string& path);

// Writes a config/controllers/*.yaml (type: state_space, domain: continuous) that loadControllerConfig()
// reads; `provenance` becomes the description and a comment block. Throws std::runtime_error on I/O errors.
void writeControllerYaml(const SynthResult& result, const std::string& path, const std::string& provenance,
                         const std::string& name = "hinf");

}  // namespace active_yoke
