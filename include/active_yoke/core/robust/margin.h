// Robust-stability margin of the yoke loop w.r.t. (dJp, dJa): r such that the loop is stable for every
// |dJp| <= r, |dJa| <= r (the paper's 1/max mu).
#pragma once

#include <functional>
#include <vector>

#include "active_yoke/core/robust/box_margin.h"
#include "active_yoke/core/robust/real_mu.h"
#include "active_yoke/core/robust/yoke_loop.h"

namespace active_yoke {

struct MuSweepOptions {
  double omega_min = 1e-2;  // [rad/s]
  double omega_max = 1e4;   // [rad/s]
  int points = 3000;        // log grid [-]
  bool refine = true;       // peak maximization, band search and band-edge bisection
  double tol = 1e-10;       // relative frequency tolerance of the refinement [-]
};

struct MuPoint {
  double omega = 0.0;  // [rad/s]
  RealMuResult mu;
};

struct MuPeak {
  double mu = 0.0;     // sup over the swept range (plus omega = 0) [-]
  double omega = 0.0;  // where [rad/s]
  double d1 = 0.0, d2 = 0.0;
  int evaluations = 0;
};

// Sweep mu_at(omega) over the log grid plus omega = 0; with refine: golden-section maximization around
// every local grid peak, bisection of band edges (change of the real-root count), and golden-section
// minimization of the near-real indicator to find bands that fall between grid points.
MuPeak sweepMu(const std::function<RealMuResult(double)>& mu_at, const MuSweepOptions& options = {},
               std::vector<MuPoint>* curve = nullptr);

struct MarginResult {
  double margin = 0.0;              // r [-]; +inf if no destabilizing (dJp, dJa) exists
  double worst_dJp = 0.0, worst_dJa = 0.0;
  double crossing_frequency = 0.0;  // [rad/s] (discrete: angle of the critical eigenvalue / T)
  bool nominal_stable = false;
  double peak_mu = 0.0;             // continuous: sup mu = 1/margin
  double verify_gap = 0.0;          // continuous: min |lambda - j omega*| over eig A(worst), / max(1, omega*)
  int evaluations = 0;
};

MarginResult continuousMargin(const YokeLoopSpec& spec, const MuSweepOptions& options = {},
                              std::vector<MuPoint>* curve = nullptr);
MarginResult discreteMargin(const YokeLoopSpec& spec, const BoxSearchOptions& options = {});
MarginResult yokeMargin(const YokeLoopSpec& spec, LoopDomain domain);

}  // namespace active_yoke
