// Largest box |delta_i| <= r (infinity norm) around a nominal point on which a parametric system stays stable.
#pragma once

#include <functional>

#include <Eigen/Dense>

namespace active_yoke {

// growth(delta) < 0 means stable: max Re(lambda) (continuous) or spectral radius - 1 (discrete).
using GrowthFunction = std::function<double(const Eigen::VectorXd& delta)>;

struct BoxSearchOptions {
  double r_max = 10.0;          // search radius: margins beyond it are reported as +inf [-]
  int directions_per_side = 8;  // ray directions per face side of the unit cube (2 params: 8 x this) [-]
  double scan_step = 0.03;      // ray scan step, relative: t_{k+1} = t_k + scan_step * max(t_k, 0.05) [-]
  double tol = 1e-5;            // absolute accuracy of the margin [-]
  double stop_below = 0.0;      // stop as soon as some crossing below this is found (a yes/no check) [-]
  int refine_candidates = 3;    // best grid directions refined by the local pattern search [-]
};

struct BoxMarginResult {
  double margin = 0.0;    // r*: smallest ||delta||_inf with growth(delta) >= 0; +inf if none within r_max
  Eigen::VectorXd worst;  // the delta reaching it (on the boundary of the r* box)
  bool nominal_stable = false;
  int evaluations = 0;
};

// Ray search: r* = min over directions u (||u||_inf = 1) of the first t with growth(t u) >= 0; directions on a
// grid over the faces of the unit cube (vertices included), each ray scanned up to the best r so far then
// bisected, and the best directions refined by a local pattern search on the face. Islands narrower than the
// scan step along every sampled ray can be missed (documented resolution).
BoxMarginResult boxStabilityMargin(const GrowthFunction& growth, int n_params, const BoxSearchOptions& options = {});

}  // namespace active_yoke
