#include "active_yoke/core/robust/yoke_loop.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

#include "active_yoke/core/control/position_controller.h"
#include "active_yoke/core/robust/eigen_balance.h"

namespace active_yoke {
namespace {

void bad(const char* field, double v, const char* allowed) {
  std::ostringstream os;
  os << field << " = " << v << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

// First-order Pade of e^{-s tau}: (1 - s tau/2)/(1 + s tau/2).
StateSpace pade(double tau) {
  Eigen::MatrixXd A(1, 1), B(1, 1), C(1, 1), D(1, 1);
  A << -2.0 / tau;
  B << 2.0 / tau;
  C << 2.0;
  D << -1.0;
  return StateSpace(A, B, C, D);
}

// Series connection u -> s1 -> s2 (SISO).
StateSpace series(const StateSpace& s1, const StateSpace& s2) {
  const int n1 = s1.states(), n2 = s2.states();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  A.topLeftCorner(n1, n1) = s1.A;
  A.bottomLeftCorner(n2, n1) = s2.B * s1.C;
  A.bottomRightCorner(n2, n2) = s2.A;
  Eigen::MatrixXd B(n1 + n2, 1);
  B << s1.B, s2.B * s1.D;
  Eigen::MatrixXd C(1, n1 + n2);
  C << s2.D * s1.C, s2.C;
  return StateSpace(A, B, C, s2.D * s1.D);
}

// The yoke row of the plant without the 1/(Jy + Jp) factor: on (theta_y, theta_m, omega_y, omega_m).
Eigen::RowVector4d yokeRow(const YokeLoopSpec& s) {
  Eigen::RowVector4d r;
  r << -(s.plant.k + s.pilot_Kp), s.plant.k, -(s.plant.f + s.pilot_Dp), s.plant.f;
  return r;
}

}  // namespace

void validate(const YokeLoopSpec& s) {
  validate(s.plant);
  if (s.use_admittance) {
    if (auto why = checkAdmittance(s.admittance)) throw std::invalid_argument("admittance: " + *why);
  }
  if (!(std::isfinite(s.sample_time) && s.sample_time > 0)) bad("sample_time", s.sample_time, "a finite number > 0 [s]");
  if (s.command_delay < 0) bad("command_delay", s.command_delay, "an integer >= 0 [samples]");
  if (!(std::isfinite(s.compensation_Jy) && s.compensation_Jy >= 0))
    bad("compensation_Jy", s.compensation_Jy, "a finite number >= 0 [kg.m^2]");
  if (!(std::isfinite(s.compensation_lead) && s.compensation_lead >= 0))
    bad("compensation_lead", s.compensation_lead, "a finite number >= 0 [s]");
  if (s.use_admittance && !(s.admittance.Ja > s.compensation_Jy)) {
    std::ostringstream os;
    os << "admittance.Ja = " << s.admittance.Ja << " kg.m^2 (felt): must be > " << s.compensation_Jy
       << " kg.m^2, the yoke inertia the compensation removes (internal Ja = Ja - Jy must stay > 0)";
    throw std::invalid_argument(os.str());
  }
  if (!(std::isfinite(s.pilot_Kp) && s.pilot_Kp >= 0)) bad("pilot_Kp", s.pilot_Kp, "a finite number >= 0 [N.m/rad]");
  if (!(std::isfinite(s.pilot_Dp) && s.pilot_Dp >= 0)) bad("pilot_Dp", s.pilot_Dp, "a finite number >= 0 [N.m.s/rad]");
}

YokeLoopSpec withYokeCompensation(YokeLoopSpec spec, bool on) {
  spec.compensation_Jy = on ? spec.plant.Jy : 0.0;
  spec.compensation_lead = on ? spec.plant.f / spec.plant.k + servoVelocityLag(spec.plant, spec.controller) : 0.0;
  return spec;
}

double servoVelocityLag(const YokePlantParams& plant, const InnerControllerModel& controller) {
  validate(plant);
  // The runtime's formula (position_controller.h) on the continuous law: k0 = K(0) = D - C A^-1 B,
  // k1 = K'(0) = -C A^-2 B. The Tustin law the runtime runs has the same k0 and k1 (s' = (2/T) tanh(sT/2)).
  const StateSpace K = controllerContinuous(controller);
  LowFrequencyGains g;
  Eigen::RowVector3d k0 = K.D.row(0), k1 = Eigen::RowVector3d::Zero();
  if (K.states() > 0) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(K.A);
    const Eigen::MatrixXd X1 = lu.solve(K.B), X2 = lu.solve(X1);
    k0 -= (K.C * X1).row(0);
    k1 = -(K.C * X2).row(0);
  }
  for (int j = 0; j < 3; ++j) {
    g.k0[j] = k0(j);
    g.k1[j] = k1(j);
  }
  return servoVelocityLag(g);
}

// ---------------------------------------------------------------------------------------------------------
// Continuous loop. What is modelled: the plant of eq. (1) with the pilot's Kp, Dp; the continuous controller
// (the inverse Tustin of a discrete one); Yref; the sampler + zero-order hold as a pure delay T/2 and the
// d-sample command delay as a delay d T, each by a first-order Pade in the command path C_theta -> C_m.
// Not modelled: aliasing, and the Tustin frequency warping of controller and Yref.
ContinuousYokeLoop buildContinuousLoop(const YokeLoopSpec& spec) {
  validate(spec);
  const StateSpace K = controllerContinuous(spec.controller);
  ContinuousYokeLoop L;
  L.n_ctrl = K.states();
  L.n_yref = spec.use_admittance ? 2 : 0;
  StateSpace chain(Eigen::MatrixXd::Zero(0, 0), Eigen::MatrixXd::Zero(0, 1), Eigen::MatrixXd::Zero(1, 0),
                   Eigen::MatrixXd::Identity(1, 1));
  if (spec.model_hold) {
    chain = series(chain, pade(0.5 * spec.sample_time));
    L.n_hold = 1;
  }
  if (spec.model_delay && spec.command_delay > 0) {
    chain = series(chain, pade(spec.command_delay * spec.sample_time));
    L.n_delay = 1;
  }
  const int np = 4, nk = L.n_ctrl, ny = L.n_yref, nc = chain.states();
  const int n = np + nk + ny + nc;
  const int ok = np, oy = np + nk, oc = np + nk + ny;
  const double k = spec.plant.k;

  // Measurements u_k = (theta_ref - theta_y, theta_m, C_mes) on the (plant, Yref) states.
  Eigen::MatrixXd Ey = Eigen::MatrixXd::Zero(3, n);
  Ey(0, 0) = -1.0;
  if (ny) {
    Ey(0, oy) = 1.0;
    Ey(0, oy + 1) = spec.compensation_lead;
  }
  Ey(1, 1) = 1.0;
  Ey(2, 0) = k;
  Ey(2, 1) = -k;
  // Controller output c on the full state.
  Eigen::MatrixXd Cc = K.D * Ey;
  Cc.block(0, ok, 1, nk) += K.C;
  // Motor torque C_m = chain(c).
  Eigen::MatrixXd Cm = chain.D(0, 0) * Cc;
  Cm.block(0, oc, 1, nc) += chain.C;

  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  using namespace plant_index;
  A(kThetaY, kOmegaY) = 1.0;
  A(kThetaM, kOmegaM) = 1.0;
  const double Jm = spec.plant.Jm, f = spec.plant.f;
  A(kOmegaM, kThetaY) = k / Jm;
  A(kOmegaM, kThetaM) = -k / Jm;
  A(kOmegaM, kOmegaY) = f / Jm;
  A(kOmegaM, kOmegaM) = -f / Jm;
  A.row(kOmegaM) += Cm / Jm;
  A.block(ok, 0, nk, n) = K.B * Ey;
  A.block(ok, ok, nk, nk) += K.A;
  if (ny) A(oy, oy + 1) = 1.0;
  A.block(oc, 0, nc, n) = chain.B * Cc;
  A.block(oc, oc, nc, nc) += chain.A;

  L.U = Eigen::MatrixXd::Zero(n, 2);
  L.V = Eigen::MatrixXd::Zero(n, 2);
  L.U(kOmegaY, 0) = 1.0;
  L.V.block(0, 0, 4, 1) = yokeRow(spec).transpose();
  L.p10 = 1.0 / spec.plant.Jy;
  if (ny) {
    L.U(oy + 1, 1) = 1.0;
    L.V(0, 1) = k;
    L.V(1, 1) = -k;
    L.V(oy, 1) = -spec.admittance.Ka;
    L.V(oy + 1, 1) = -spec.admittance.Da;
    const double Ja_int = spec.internalJa(spec.admittance.Ja);
    L.p20 = 1.0 / Ja_int;
    L.rho_a = spec.admittance.Ja / Ja_int;
  }
  L.A_nom = A + L.U * Eigen::Vector2d(L.p10, L.p20).asDiagonal() * L.V.transpose();
  L.b_pilot = Eigen::VectorXd::Zero(n);
  L.b_pilot(kOmegaY) = 1.0;
  L.c_theta_y = Eigen::RowVectorXd::Zero(n);
  L.c_theta_y(kThetaY) = 1.0;

  // Modal form of the balanced A_nom (eigen_balance.h): A_bal = D^-1 A_nom D, so T = D T_bal.
  Eigen::MatrixXd A_bal = L.A_nom;
  Eigen::VectorXd scale;
  balanceForEigenvalues(A_bal, &scale);
  Eigen::EigenSolver<Eigen::MatrixXd> es(A_bal);
  const Eigen::MatrixXcd T = scale.cast<std::complex<double>>().asDiagonal() * es.eigenvectors();
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(T);
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(T);
  const Eigen::VectorXd sv = svd.singularValues();
  if (es.info() == Eigen::Success && sv(sv.size() - 1) > 1e-9 * sv(0)) {
    L.use_modal = true;
    L.lambda = es.eigenvalues();
    L.L = Eigen::Vector2d(L.p10, L.p20).asDiagonal() * L.V.transpose().cast<std::complex<double>>() * T;
    L.Rt = lu.solve(L.U.cast<std::complex<double>>());
  }
  return L;
}

Eigen::MatrixXd ContinuousYokeLoop::A(double dJp, double dJa) const {
  const double p1 = p10 / (1.0 + dJp), p2 = p20 / (1.0 + rho_a * dJa);
  return A_nom + U * Eigen::Vector2d(p1 - p10, p2 - p20).asDiagonal() * V.transpose();
}

Eigen::Matrix2cd ContinuousYokeLoop::M(std::complex<double> s) const {
  Eigen::Matrix2cd G;
  if (use_modal) {
    G.setZero();
    for (int i = 0; i < lambda.size(); ++i) {
      const std::complex<double> w = 1.0 / (s - lambda(i));
      G += w * L.col(i) * Rt.row(i);
    }
  } else {
    const int n = static_cast<int>(A_nom.rows());
    const Eigen::MatrixXcd Z = (s * Eigen::MatrixXcd::Identity(n, n) - A_nom.cast<std::complex<double>>())
                                   .partialPivLu()
                                   .solve(U.cast<std::complex<double>>());
    G = Eigen::Vector2d(p10, p20).asDiagonal() * V.transpose().cast<std::complex<double>>() * Z;
  }
  Eigen::Matrix2cd M = -(Eigen::Matrix2cd::Identity() + G);
  M.col(1) *= rho_a;  // dJa is on the felt Ja: the internal relative variation is rho_a dJa
  if (p20 == 0.0) {  // no admittance: dJa has no effect
    M(0, 1) = M(1, 0) = M(1, 1) = 0.0;
  }
  return M;
}

StateSpace ContinuousYokeLoop::pilotToYoke(double dJp, double dJa) const {
  const double p1 = p10 / (1.0 + dJp);
  return StateSpace(A(dJp, dJa), b_pilot * p1, c_theta_y, Eigen::MatrixXd::Zero(1, 1));
}

// ---------------------------------------------------------------------------------------------------------
DiscreteYokeLoop::DiscreteYokeLoop(const YokeLoopSpec& spec) : spec_(spec) {
  validate(spec_);
  ctrl_ = controllerDiscrete(spec_.controller, spec_.sample_time);
  nk_ = ctrl_.states();
  ny_ = spec_.use_admittance ? 2 : 0;
  n_ = 4 + nk_ + ny_ + spec_.command_delay;
  Phi_ = Eigen::MatrixXd::Zero(n_, n_);
  balanced_ = Eigen::MatrixXd::Zero(n_, n_);
  eig_ = Eigen::EigenSolver<Eigen::MatrixXd>(n_);
  Cp_.setZero();
  Cp_(0, 0) = 1.0;
  Cp_(1, 1) = 1.0;
  Cp_(2, 0) = spec_.plant.k;
  Cp_(2, 1) = -spec_.plant.k;
}

void DiscreteYokeLoop::plantZoh(double dJp) {
  if (have_plant_ && dJp == cached_dJp_) return;
  const double J = spec_.plant.Jy * (1.0 + dJp);
  const double Jm = spec_.plant.Jm, k = spec_.plant.k, f = spec_.plant.f;
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M(0, 2) = 1.0;
  M(1, 3) = 1.0;
  M.block<1, 4>(2, 0) = yokeRow(spec_) / J;
  M(3, 0) = k / Jm;
  M(3, 1) = -k / Jm;
  M(3, 2) = f / Jm;
  M(3, 3) = -f / Jm;
  M(2, 4) = 1.0 / J;   // C_p
  M(3, 5) = 1.0 / Jm;  // C_m
  M *= spec_.sample_time;
  const Eigen::Matrix<double, 6, 6> E = M.exp();
  Ap_ = E.block<4, 4>(0, 0);
  Bp_ = E.block<4, 2>(0, 4);
  cached_dJp_ = dJp;
  have_plant_ = true;
}

void DiscreteYokeLoop::yrefTustin(double dJa) {
  if (!ny_ || (have_yref_ && dJa == cached_dJa_)) return;
  const double Ja = spec_.internalJa(spec_.admittance.Ja * (1.0 + dJa));
  const double beta = 2.0 / spec_.sample_time;
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -spec_.admittance.Ka / Ja, -spec_.admittance.Da / Ja;
  const Eigen::Vector2d B(0.0, 1.0 / Ja);
  const Eigen::RowVector2d C(1.0, spec_.compensation_lead);
  const Eigen::Matrix2d inv = (beta * Eigen::Matrix2d::Identity() - A).inverse();
  const double g = std::sqrt(2.0 * beta);
  Ay_ = inv * (beta * Eigen::Matrix2d::Identity() + A);
  By_ = g * inv * B;
  Cy_ = g * C * inv;
  Dy_ = C * inv * B;
  cached_dJa_ = dJa;
  have_yref_ = true;
}

const Eigen::MatrixXd& DiscreteYokeLoop::transition(double dJp, double dJa) {
  plantZoh(dJp);
  yrefTustin(dJa);
  const int ok = 4, oy = 4 + nk_, ow = 4 + nk_ + ny_, d = spec_.command_delay;
  Phi_.setZero();
  // u_k = (theta_ref - theta_y, theta_m, C_mes) as rows over (plant | Yref) states.
  Eigen::Matrix<double, 3, 4> Ep = Eigen::Matrix<double, 3, 4>::Zero();
  Ep.row(0) = -Cp_.row(0);
  Ep.row(1) = Cp_.row(1);
  Ep.row(2) = Cp_.row(2);
  if (ny_) Ep.row(0) += Dy_ * Cp_.row(2);
  Eigen::Matrix<double, 3, 2> Eyr = Eigen::Matrix<double, 3, 2>::Zero();
  if (ny_) Eyr.row(0) = Cy_;
  // Controller output c = Ck xk + Dk u_k.
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(n_);
  c.segment(0, 4) = ctrl_.D * Ep;
  if (nk_) c.segment(ok, nk_) = ctrl_.C;
  if (ny_) c.segment(oy, 2) = ctrl_.D * Eyr;
  // Plant.
  Phi_.block(0, 0, 4, 4) = Ap_;
  if (d == 0) {
    Phi_.topRows(4) += Bp_.col(1) * c;
  } else {
    Phi_.block(0, ow + d - 1, 4, 1) += Bp_.col(1);
  }
  // Controller.
  if (nk_) {
    Phi_.block(ok, 0, nk_, 4) = ctrl_.B * Ep;
    Phi_.block(ok, ok, nk_, nk_) = ctrl_.A;
    if (ny_) Phi_.block(ok, oy, nk_, 2) = ctrl_.B * Eyr;
  }
  // Yref driven by C_mes[k].
  if (ny_) {
    Phi_.block(oy, 0, 2, 4) = By_ * Cp_.row(2);
    Phi_.block(oy, oy, 2, 2) = Ay_;
  }
  // Delay line w_1 = c[k-1], ..., w_d = c[k-d].
  if (d > 0) {
    Phi_.row(ow) = c;
    for (int i = 1; i < d; ++i) Phi_(ow + i, ow + i - 1) = 1.0;
  }
  return Phi_;
}

void DiscreteYokeLoop::eigenvaluesOfPhi() {
  // Balanced first: the controller's realization makes ||Phi|| ~ 1e8, and unbalanced the eigenvalues near
  // z = 1 are off by 1e-4 (eigen_balance.h).
  balanced_ = Phi_;
  balanceForEigenvalues(balanced_);
  eig_.compute(balanced_, false);
}

double DiscreteYokeLoop::spectralRadius(double dJp, double dJa) {
  // Eigen's real Schur iteration need not terminate on non-finite entries: such a loop counts as unstable.
  if (!transition(dJp, dJa).allFinite()) return std::numeric_limits<double>::infinity();
  eigenvaluesOfPhi();
  return eig_.eigenvalues().cwiseAbs().maxCoeff();
}

std::complex<double> DiscreteYokeLoop::dominantEigenvalue(double dJp, double dJa) {
  if (!transition(dJp, dJa).allFinite())
    return std::complex<double>(std::numeric_limits<double>::infinity(), 0.0);
  eigenvaluesOfPhi();
  int i = 0;
  eig_.eigenvalues().cwiseAbs().maxCoeff(&i);
  return eig_.eigenvalues()(i);
}

StateSpace DiscreteYokeLoop::pilotToYoke(double dJp, double dJa) {
  const Eigen::MatrixXd Phi = transition(dJp, dJa);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n_, 1);
  B.block(0, 0, 4, 1) = Bp_.col(0);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(1, n_);
  C(0, 0) = 1.0;
  return StateSpace(Phi, B, C, Eigen::MatrixXd::Zero(1, 1), spec_.sample_time);
}

}  // namespace active_yoke

namespace active_yoke {

void DiscreteYokeLoop::setPilot(double Kp, double Dp) {
  if (!(std::isfinite(Kp) && Kp >= 0)) bad("pilot_Kp", Kp, "a finite number >= 0 [N.m/rad]");
  if (!(std::isfinite(Dp) && Dp >= 0)) bad("pilot_Dp", Dp, "a finite number >= 0 [N.m.s/rad]");
  spec_.pilot_Kp = Kp;
  spec_.pilot_Dp = Dp;
  have_plant_ = false;
}

void DiscreteYokeLoop::setAdmittance(const AdmittanceParams& a) {
  if (auto why = checkAdmittance(a)) throw std::invalid_argument("admittance: " + *why);
  if (!(a.Ja > spec_.compensation_Jy)) bad("admittance.Ja (felt)", a.Ja, "> compensation_Jy [kg.m^2]");
  spec_.admittance = a;
  have_yref_ = false;
}

}  // namespace active_yoke
