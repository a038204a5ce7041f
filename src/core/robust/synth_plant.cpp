#include "active_yoke/core/robust/synth_plant.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "active_yoke/core/lti/discretization.h"

namespace active_yoke {
namespace {

void require(bool ok, const char* field, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream os;
  os << field << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

// G2 after G1 (u -> G1 -> G2 -> y), states (x2, x1) so a plant placed downstream keeps its state indices.
StateSpace series(const StateSpace& g1, const StateSpace& g2) {
  const int n1 = g1.states(), n2 = g2.states();
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  s.A.topLeftCorner(n2, n2) = g2.A;
  s.A.topRightCorner(n2, n1) = g2.B * g1.C;
  s.A.bottomRightCorner(n1, n1) = g1.A;
  s.B.resize(n1 + n2, g1.inputs());
  s.B << g2.B * g1.D, g1.B;
  s.C.resize(g2.outputs(), n1 + n2);
  s.C << g2.C, g2.D * g1.C;
  s.D = g2.D * g1.D;
  return s;
}

// First-order section g (s + z)/(s + p) with B scaled by p so entries stay O(g).
StateSpace leadLag(double g, double z, double p) {
  StateSpace s(Eigen::MatrixXd::Constant(1, 1, -p), Eigen::MatrixXd::Constant(1, 1, p),
               Eigen::MatrixXd::Constant(1, 1, g * (z - p) / p), Eigen::MatrixXd::Constant(1, 1, g));
  return s;
}

}  // namespace

void validate(const SynthWeights& w) {
  require(std::isfinite(w.wn) && w.wn > 0, "wn", w.wn, "a finite number > 0 [rad/s]");
  require(std::isfinite(w.zeta) && w.zeta > 0 && w.zeta <= 10, "zeta", w.zeta, "in (0, 10] [-]");
  require(std::isfinite(w.eps) && w.eps > 0 && w.eps < w.wn, "eps", w.eps,
          "a finite number in (0, wn = " + std::to_string(w.wn) + ") [rad/s]");
  require(std::isfinite(w.w2_corner) && w.w2_corner > 0, "w2_corner", w.w2_corner, "a finite number > 0 [rad/s]");
  require(std::isfinite(w.w2_gain) && w.w2_gain > 0, "w2_gain", w.w2_gain, "a finite number > 0 [rad/N.m]");
  require(std::isfinite(w.w2_high) && w.w2_high > w.w2_corner, "w2_high", w.w2_high,
          "a finite number > w2_corner = " + std::to_string(w.w2_corner) + " [rad/s]");
}

StateSpace weightW1(const SynthWeights& w) {
  validate(w);
  // W1 = 1 + (-eps s + wn^2 - 2 zeta wn eps)/(s^2 + (eps + 2 zeta wn) s + 2 zeta wn eps).
  const double c = 2.0 * w.zeta * w.wn;
  const double a1 = w.eps + c, a0 = c * w.eps;
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << -a1, 1.0, -a0, 0.0;
  B << -w.eps, w.wn * w.wn - c * w.eps;
  C << 1.0, 0.0;
  D << 1.0;
  return StateSpace(A, B, C, D);
}

StateSpace weightW2(const SynthWeights& w) {
  validate(w);
  // w2_gain (1 + s/wc)^2/(1 + s/wh)^2 = two sections g (s + wc)/(s + wh), g = sqrt(w2_gain) wh/wc.
  const double g = std::sqrt(w.w2_gain) * w.w2_high / w.w2_corner;
  const StateSpace sec = leadLag(g, w.w2_corner, w.w2_high);
  return series(sec, sec);
}

StateSpace padeDelay(double tau) {
  require(std::isfinite(tau) && tau > 0, "tau", tau, "a finite number > 0 [s]");
  return StateSpace(Eigen::MatrixXd::Constant(1, 1, -2.0 / tau), Eigen::MatrixXd::Constant(1, 1, 2.0 / tau),
                    Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Constant(1, 1, -1.0));
}

StateSpace delayedPlant(const YokePlantParams& plant, double T, int d) {
  require(std::isfinite(T) && T >= 0, "sample_time", T, "a finite number >= 0 [s]");
  require(d >= 0, "delay_samples", d, "an integer >= 0 [samples]");
  const StateSpace full = yokePlantModel(plant);
  StateSpace g(full.A, full.B.col(plant_index::kMotorTorque), full.C, full.D.col(plant_index::kMotorTorque));
  // Command path: controller -> hold Pade -> delay Pade -> plant. series() keeps the downstream states first.
  if (d > 0) g = series(padeDelay(d * T), g);
  if (T > 0) g = series(padeDelay(0.5 * T), g);
  return g;
}

GeneralizedPlant buildGeneralizedPlant(const YokePlantParams& plant, const SynthWeights& weights, double T,
                                       int d) {
  const StateSpace g = delayedPlant(plant, T, d);
  const StateSpace w1 = weightW1(weights), w2 = weightW2(weights);
  const int nl = g.states(), n1 = w1.states(), n2 = w2.states(), n = nl + n1 + n2;
  const Eigen::RowVectorXd c_theta = g.C.row(plant_index::kOutThetaY);

  GeneralizedPlant gp;
  gp.n_loop = nl;
  StateSpace& P = gp.P;
  P.A = Eigen::MatrixXd::Zero(n, n);
  P.B = Eigen::MatrixXd::Zero(n, 2);
  P.C = Eigen::MatrixXd::Zero(5, n);
  P.D = Eigen::MatrixXd::Zero(5, 2);
  // Loop: driven by u only.
  P.A.topLeftCorner(nl, nl) = g.A;
  P.B.block(0, 1, nl, 1) = g.B;
  // W1 driven by e = r - theta_y.
  P.A.block(nl, 0, n1, nl) = -w1.B * c_theta;
  P.A.block(nl, nl, n1, n1) = w1.A;
  P.B.block(nl, 0, n1, 1) = w1.B;
  // W2 driven by u.
  P.A.block(nl + n1, nl + n1, n2, n2) = w2.A;
  P.B.block(nl + n1, 1, n2, 1) = w2.B;
  // z1 = W1 e, z2 = W2 u.
  P.C.block(0, 0, 1, nl) = -w1.D * c_theta;
  P.C.block(0, nl, 1, n1) = w1.C;
  P.D(0, 0) = w1.D(0, 0);
  P.C.block(1, nl + n1, 1, n2) = w2.C;
  P.D(1, 1) = w2.D(0, 0);
  // y = (e, theta_m, C_mes).
  P.C.block(2, 0, 1, nl) = -c_theta;
  P.D(2, 0) = 1.0;
  P.C.block(3, 0, 1, nl) = g.C.row(plant_index::kOutThetaM);
  P.C.block(4, 0, 1, nl) = g.C.row(plant_index::kOutTorque);
  return gp;
}

StateSpace closeLoop(const GeneralizedPlant& gp, const StateSpace& K) {
  const StateSpace& P = gp.P;
  if (K.inputs() != gp.ny || K.outputs() != gp.nu || K.isDiscrete()) {
    throw std::invalid_argument("closeLoop: K must be continuous with " + std::to_string(gp.ny) + " inputs and " +
                                std::to_string(gp.nu) + " output(s)");
  }
  K.validate("closeLoop: K");
  const int n = P.states(), nk = K.states(), nz = gp.nz, nw = gp.nw;
  const Eigen::MatrixXd B1 = P.B.leftCols(nw), B2 = P.B.rightCols(gp.nu);
  const Eigen::MatrixXd C1 = P.C.topRows(nz), C2 = P.C.bottomRows(gp.ny);
  const Eigen::MatrixXd D11 = P.D.topLeftCorner(nz, nw), D12 = P.D.topRightCorner(nz, gp.nu);
  const Eigen::MatrixXd D21 = P.D.bottomLeftCorner(gp.ny, nw), D22 = P.D.bottomRightCorner(gp.ny, gp.nu);
  if (D22.norm() != 0.0) throw std::invalid_argument("closeLoop: D22 must be 0");
  StateSpace T;
  T.A.resize(n + nk, n + nk);
  T.A << P.A + B2 * K.D * C2, B2 * K.C, K.B * C2, K.A;
  T.B.resize(n + nk, nw);
  T.B << B1 + B2 * K.D * D21, K.B * D21;
  T.C.resize(nz, n + nk);
  T.C << C1 + D12 * K.D * C2, D12 * K.C;
  T.D = D11 + D12 * K.D * D21;
  return T;
}

Eigen::MatrixXd loopMatrix(const StateSpace& g, const StateSpace& K) {
  // r = 0: y = (-theta_y, theta_m, C_mes) = M C x.
  Eigen::MatrixXd Cy = g.C;
  Cy.row(plant_index::kOutThetaY) *= -1.0;
  const int n = g.states(), nk = K.states();
  Eigen::MatrixXd A(n + nk, n + nk);
  A << g.A + g.B * K.D * Cy, g.B * K.C, K.B * Cy, K.A;
  return A;
}

Eigen::MatrixXd sampledLoopMatrix(const YokePlantParams& plant, const StateSpace& K, double T, int d) {
  require(std::isfinite(T) && T > 0, "sample_time", T, "a finite number > 0 [s]");
  require(d >= 0, "delay_samples", d, "an integer >= 0 [samples]");
  const StateSpace full = yokePlantModel(plant);
  const StateSpace pc(full.A, full.B.col(plant_index::kMotorTorque), full.C,
                      full.D.col(plant_index::kMotorTorque));
  const StateSpace pd = discretizeZoh(pc, T);
  StateSpace kd = K;
  if (!K.isDiscrete()) {
    kd = discretizeTustin(K, T);
  } else if (std::abs(K.sample_time - T) > 1e-12 * T) {
    throw std::invalid_argument("sampledLoopMatrix: discrete K has period " + std::to_string(K.sample_time) +
                                " s, the loop " + std::to_string(T) + " s");
  }
  Eigen::MatrixXd Cy = pd.C;
  Cy.row(plant_index::kOutThetaY) *= -1.0;
  const int np = pd.states(), nk = kd.states(), n = np + d + nk;
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(n, n);
  // u[k] = Ck xk + Dk Cy xp: the row vector of u over the full state.
  Eigen::RowVectorXd u_row = Eigen::RowVectorXd::Zero(n);
  u_row.head(np) = kd.D * Cy;
  u_row.tail(nk) = kd.C;
  Phi.topLeftCorner(np, np) = pd.A;
  if (d == 0) {
    Phi.topRows(np) += pd.B * u_row;
  } else {
    Phi.block(0, np + d - 1, np, 1) = pd.B;  // applied command: oldest entry of the delay line
    Phi.row(np) = u_row;                     // q1[k+1] = u[k]
    for (int i = 1; i < d; ++i) Phi(np + i, np + i - 1) = 1.0;
  }
  Phi.block(np + d, 0, nk, np) = kd.B * Cy;
  Phi.bottomRightCorner(nk, nk) = kd.A;
  return Phi;
}

double spectralAbscissa(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return -std::numeric_limits<double>::infinity();
  return A.eigenvalues().real().maxCoeff();
}

double spectralRadius(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return 0.0;
  return A.eigenvalues().cwiseAbs().maxCoeff();
}

StateSpace canonicalController(double a0, double a1, const Eigen::Matrix<double, 2, 3>& B,
                               const Eigen::RowVector3d& D) {
  Eigen::MatrixXd A(2, 2), C(1, 2);
  A << -a1, 1.0, -a0, 0.0;
  C << 1.0, 0.0;
  return StateSpace(A, Eigen::MatrixXd(B), C, Eigen::MatrixXd(D));
}

}  // namespace active_yoke
