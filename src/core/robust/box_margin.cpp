#include "active_yoke/core/robust/box_margin.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace active_yoke {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Searcher {
  const GrowthFunction& g;
  const BoxSearchOptions& o;
  int n;
  int evals = 0;
  Eigen::VectorXd tmp;

  double eval(const Eigen::VectorXd& u, double t) {
    ++evals;
    tmp = t * u;
    const double v = g(tmp);
    return std::isnan(v) ? kInf : v;  // a failed evaluation counts as unstable
  }

  // First t in (0, t_lim] with growth >= 0 along u (scan + bisection), or +inf.
  double ray(const Eigen::VectorXd& u, double t_lim) {
    double t0 = 0.0;
    while (t0 < t_lim) {
      double t1 = std::min(t_lim, t0 + o.scan_step * std::max(t0, 0.25));
      if (eval(u, t1) >= 0.0) return bisect(u, t0, t1);
      t0 = t1;
    }
    return kInf;
  }

  double bisect(const Eigen::VectorXd& u, double lo, double hi) {
    while (hi - lo > 0.25 * o.tol) {
      const double mid = 0.5 * (lo + hi);
      (eval(u, mid) >= 0.0 ? hi : lo) = mid;
    }
    return hi;
  }

  // Local version near a known crossing t_ref: crossing along u below t_ref, assuming the unstable set is
  // locally a smooth region around the reference crossing.
  double local(const Eigen::VectorXd& u, double t_ref) {
    if (eval(u, t_ref) < 0.0) return kInf;
    const double lo = std::max(0.0, t_ref * 0.9);
    if (eval(u, lo) >= 0.0) return ray(u, lo);
    return bisect(u, lo, t_ref);
  }
};

// Point of the unit-cube surface: face (axis, sign) with the other coordinates c (in [-1, 1]).
Eigen::VectorXd facePoint(int n, int axis, double sign, const Eigen::VectorXd& c) {
  Eigen::VectorXd u(n);
  for (int i = 0, j = 0; i < n; ++i) u(i) = (i == axis) ? sign : c(j++);
  return u;
}

}  // namespace

BoxMarginResult boxStabilityMargin(const GrowthFunction& growth, int n, const BoxSearchOptions& o) {
  if (n < 1) throw std::invalid_argument("boxStabilityMargin: n_params must be >= 1");
  if (!(o.r_max > 0) || !(o.scan_step > 0) || !(o.tol > 0) || o.directions_per_side < 1)
    throw std::invalid_argument("boxStabilityMargin: r_max, scan_step, tol must be > 0 and directions_per_side >= 1");
  Searcher s{growth, o, n, 0, Eigen::VectorXd(n)};
  BoxMarginResult res;
  res.worst = Eigen::VectorXd::Zero(n);
  if (s.eval(Eigen::VectorXd::Zero(n), 0.0) >= 0.0) {
    res.nominal_stable = false;
    res.margin = 0.0;
    res.evaluations = s.evals;
    return res;
  }
  res.nominal_stable = true;

  // Directions: a grid on each face (including edges and vertices), vertices first, duplicates removed.
  const int N = o.directions_per_side;
  std::vector<Eigen::VectorXd> dirs;
  auto add = [&](const Eigen::VectorXd& u) {
    for (const auto& d : dirs)
      if ((d - u).cwiseAbs().maxCoeff() < 1e-12) return;
    dirs.push_back(u);
  };
  for (int v = 0; v < (1 << n); ++v) {
    Eigen::VectorXd u(n);
    for (int i = 0; i < n; ++i) u(i) = (v >> i & 1) ? 1.0 : -1.0;
    add(u);
  }
  const int m = n - 1;
  int cells = 1;
  for (int i = 0; i < m; ++i) cells *= (N + 1);
  for (int axis = 0; axis < n; ++axis)
    for (double sign : {1.0, -1.0})
      for (int c = 0; c < cells; ++c) {
        Eigen::VectorXd cc(m);
        for (int i = 0, r = c; i < m; ++i, r /= (N + 1)) cc(i) = -1.0 + 2.0 * (r % (N + 1)) / N;
        add(facePoint(n, axis, sign, cc));
      }

  double best = kInf;
  std::vector<std::pair<double, int>> found;
  for (int i = 0; i < static_cast<int>(dirs.size()); ++i) {
    const double t = s.ray(dirs[i], std::min(best, o.r_max));
    if (t < kInf) {
      found.emplace_back(t, i);
      if (t < best) {
        best = t;
        res.worst = t * dirs[i];
      }
    }
    if (best < o.stop_below) break;
  }
  // Local pattern search over the face coordinates around the best grid directions.
  std::sort(found.begin(), found.end());
  if (best >= o.stop_below) {
    for (int k = 0; k < std::min<int>(o.refine_candidates, found.size()); ++k) {
      Eigen::VectorXd u = dirs[found[k].second];
      double tu = found[k].first;
      double h = 1.0 / N;
      while (h > 1e-7) {
        bool improved = false;
        for (int i = 0; i < n && !improved; ++i) {
          for (double step : {h, -h}) {
            Eigen::VectorXd v = u;
            v(i) = std::max(-1.0, std::min(1.0, v(i) + step));
            if (v.cwiseAbs().maxCoeff() < 1.0 - 1e-15) continue;  // left the surface
            if ((v - u).cwiseAbs().maxCoeff() == 0.0) continue;
            const double tv = s.local(v, tu);
            if (tv < tu) {
              u = v;
              tu = tv;
              improved = true;
              break;
            }
          }
        }
        if (!improved) h *= 0.5;
      }
      if (tu < best) {
        best = tu;
        res.worst = tu * u;
      }
    }
  }
  res.margin = best;
  res.evaluations = s.evals;
  return res;
}

}  // namespace active_yoke
