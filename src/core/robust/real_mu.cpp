#include "active_yoke/core/robust/real_mu.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace active_yoke {
namespace {

using cd = std::complex<double>;

cd polyval(const Eigen::VectorXcd& c, cd x) {
  cd v = 0.0;
  for (int i = static_cast<int>(c.size()) - 1; i >= 0; --i) v = v * x + c(i);
  return v;
}

// Roots of sum c_i x^i by the companion matrix; leading coefficients below `tiny` are dropped (the
// corresponding roots are at infinity and cannot be worst cases).
Eigen::VectorXcd polyRoots(const Eigen::VectorXcd& c, double tiny) {
  int deg = static_cast<int>(c.size()) - 1;
  while (deg > 0 && std::abs(c(deg)) <= tiny) --deg;
  if (deg <= 0) return Eigen::VectorXcd();
  if (deg == 1) {
    Eigen::VectorXcd r(1);
    r(0) = -c(0) / c(1);
    return r;
  }
  Eigen::MatrixXcd comp = Eigen::MatrixXcd::Zero(deg, deg);
  for (int i = 1; i < deg; ++i) comp(i, i - 1) = 1.0;
  for (int i = 0; i < deg; ++i) comp(i, deg - 1) = -c(i) / c(deg);
  return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(comp, false).eigenvalues();
}

bool isReal(cd x) { return std::abs(x.imag()) <= 1e-7 * (1.0 + std::abs(x)); }

struct Best {
  double r = std::numeric_limits<double>::infinity();
  double d1 = 0.0, d2 = 0.0;
  void offer(double x, double y) {
    const double rr = std::max(std::abs(x), std::abs(y));
    if (rr < r) {
      r = rr;
      d1 = x;
      d2 = y;
    }
  }
};

// On a real x, the d2 that best solves a(x) + d2 b(x) = 0, if it solves it (relative residual check).
bool solveD2(const Eigen::Vector3cd& a, const Eigen::Vector3cd& b, double x, double scale, double* d2) {
  const cd ax = polyval(a, x), bx = polyval(b, x);
  const double nb = std::norm(bx);
  const double mag = scale * (1.0 + x * x);
  if (std::sqrt(nb) <= 1e-12 * mag) {
    if (std::abs(ax) <= 1e-9 * mag) {  // a = b = 0: any d2 works
      *d2 = 0.0;
      return true;
    }
    return false;
  }
  *d2 = -(ax * std::conj(bx)).real() / nb;
  return std::abs(ax + *d2 * bx) <= 1e-6 * (std::abs(ax) + std::abs(*d2 * bx) + 1e-300);
}

}  // namespace

RealMuResult realMuFromPolys(const Eigen::Vector3cd& a, const Eigen::Vector3cd& b) {
  RealMuResult res;
  double scale = 0.0;
  for (int i = 0; i < 3; ++i) scale = std::max(scale, std::max(std::abs(a(i)), std::abs(b(i))));
  if (scale == 0.0) return res;
  // q(x) = Im(a(x) conj(b(x))) for real x, degree <= 4.
  Eigen::VectorXcd q = Eigen::VectorXcd::Zero(5);
  double qscale = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      q(i + j) += (a(i) * std::conj(b(j))).imag();
      qscale = std::max(qscale, std::abs(a(i)) * std::abs(b(j)));
    }
  Best best;
  const bool degenerate = q.cwiseAbs().maxCoeff() <= 1e-13 * qscale;
  if (!degenerate) {
    const Eigen::VectorXcd roots = polyRoots(q, 1e-14 * qscale);
    double near = std::numeric_limits<double>::infinity();
    for (int i = 0; i < roots.size(); ++i) {
      if (!isReal(roots(i))) {
        near = std::min(near, std::abs(roots(i).imag()) / (1.0 + std::abs(roots(i))));
        continue;
      }
      ++res.real_roots;
      double d2;
      if (solveD2(a, b, roots(i).real(), scale, &d2)) best.offer(roots(i).real(), d2);
    }
    res.near_real = std::isfinite(near) ? near : 1.0;
  } else {
    res.real_roots = -1;
    // The solution set is the curve d2 = g(x) = -a/b; min max(|x|, |g|) lies where g = +-x or at g' = 0.
    Eigen::VectorXcd cand_p(4), cand_m(4);
    for (int i = 0; i < 4; ++i) {
      const cd ai = i < 3 ? a(i) : cd(0.0), bprev = i > 0 ? b(i - 1) : cd(0.0);
      cand_p(i) = ai + bprev;  // a(x) + x b(x)
      cand_m(i) = ai - bprev;  // a(x) - x b(x)
    }
    Eigen::VectorXcd stat(3);
    stat << a(1) * b(0) - a(0) * b(1), 2.0 * (a(2) * b(0) - a(0) * b(2)), a(2) * b(1) - a(1) * b(2);
    for (const Eigen::VectorXcd* c : {&cand_p, &cand_m, &stat}) {
      const Eigen::VectorXcd roots = polyRoots(*c, 1e-14 * scale * scale);
      for (int i = 0; i < roots.size(); ++i) {
        if (!isReal(roots(i))) continue;
        double d2;
        if (solveD2(a, b, roots(i).real(), scale, &d2)) best.offer(roots(i).real(), d2);
      }
    }
    // x = 0 end of the curve (d1 = 0 direction).
    double d2;
    if (solveD2(a, b, 0.0, scale, &d2)) best.offer(0.0, d2);
  }
  if (std::isfinite(best.r) && best.r > 0.0) {
    res.mu = 1.0 / best.r;
    res.d1 = best.d1;
    res.d2 = best.d2;
  } else if (best.r == 0.0) {
    res.mu = std::numeric_limits<double>::infinity();
  }
  return res;
}

RealMuResult realMuRepeated(const Eigen::Matrix3cd& M) {
  const cd det01 = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
  const cd det02 = M(0, 0) * M(2, 2) - M(0, 2) * M(2, 0);
  const cd det12 = M(1, 1) * M(2, 2) - M(1, 2) * M(2, 1);
  Eigen::Vector3cd a, b;
  a << 1.0, -(M(0, 0) + M(1, 1)), det01;
  b << -M(2, 2), det02 + det12, -M.determinant();
  return realMuFromPolys(a, b);
}

RealMuResult realMu2(const Eigen::Matrix2cd& M) {
  Eigen::Vector3cd a, b;
  a << 1.0, -M(0, 0), 0.0;
  b << -M(1, 1), M.determinant(), 0.0;
  return realMuFromPolys(a, b);
}

double realMuRankOne(const Eigen::VectorXcd& z) {
  // Convex piecewise-linear in x: the minimum is at a breakpoint x = -Re z_i / Im z_i (or x = 0 if all real).
  auto f = [&](double x) {
    double s = 0.0;
    for (int i = 0; i < z.size(); ++i) s += std::abs(z(i).real() + x * z(i).imag());
    return s;
  };
  double best = f(0.0);
  for (int i = 0; i < z.size(); ++i)
    if (z(i).imag() != 0.0) best = std::min(best, f(-z(i).real() / z(i).imag()));
  return best;
}

}  // namespace active_yoke
