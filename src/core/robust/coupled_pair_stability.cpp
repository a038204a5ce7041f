#include "active_yoke/core/robust/coupled_pair_stability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

#include "active_yoke/core/robust/controller_model.h"

namespace active_yoke {
namespace {

[[noreturn]] void bad(const std::string& field, double v, const char* allowed) {
  std::ostringstream os;
  os << "coupled pair: " << field << " = " << v << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

// Axis points of [lo, hi]: n evenly spaced, one when the range is a point.
std::vector<double> axis(double lo, double hi, int n) {
  if (!(hi > lo)) return {lo};
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * i / (n - 1));
  return v;
}

}  // namespace

LinearCoupling LinearCoupling::scaled(double f) const {
  LinearCoupling c = *this;
  c.pilot_stiffness *= f;
  c.pilot_damping *= f;
  c.copilot_stiffness *= f;
  c.copilot_damping *= f;
  return c;
}

LinearCoupling rigidLinearCoupling(double sync_stiffness, double sync_damping) {
  LinearCoupling c;
  c.pilot_from_copilot_torque = c.copilot_from_pilot_torque = 1.0;
  c.pilot_stiffness = c.copilot_stiffness = sync_stiffness;
  c.pilot_damping = c.copilot_damping = sync_damping;
  return c;
}

LinearCoupling springLinearCoupling(double Kc, double Dc) {
  LinearCoupling c;
  c.pilot_stiffness = c.copilot_stiffness = Kc;
  c.pilot_damping = c.copilot_damping = Dc;
  return c;
}

LinearCoupling followerLinearCoupling(bool copilot_follows, double follow_stiffness) {
  LinearCoupling c;
  (copilot_follows ? c.copilot_stiffness : c.pilot_stiffness) = follow_stiffness;
  return c;
}

CoupledPairModel::CoupledPairModel(const CoupledPairSpec& spec) : spec_(spec) {
  const YokeLoopSpec* specs[2] = {&spec_.pilot, &spec_.copilot};
  for (int i = 0; i < 2; ++i) {
    validate(*specs[i]);
    if (!specs[i]->use_admittance) bad(i ? "copilot.use_admittance" : "pilot.use_admittance", 0, "true (the coupling acts at the admittance input)");
    yokes_[i].ctrl = controllerDiscrete(specs[i]->controller, specs[i]->sample_time);
    yokes_[i].nk = yokes_[i].ctrl.states();
  }
  if (spec_.coupling_delay < 1 || spec_.coupling_delay > 10)
    bad("coupling_delay", spec_.coupling_delay, "in [1, 10] [cycles]");
  if (spec_.max_coupling_delay < 1 || spec_.max_coupling_delay > 10)
    bad("max_coupling_delay", spec_.max_coupling_delay, "in [1, 10] [cycles]");
  chain_ = spec_.coupling_delay - 1;
  if (spec_.pilot.sample_time != spec_.copilot.sample_time)
    bad("copilot.sample_time", spec_.copilot.sample_time, "equal to the pilot's (one clock for the pair) [s]");
  const double T = spec_.pilot.sample_time;
  if (!(std::isfinite(spec_.rate_filter_hz) && spec_.rate_filter_hz > 0 && spec_.rate_filter_hz <= 0.5 / T))
    bad("rate_filter_hz", spec_.rate_filter_hz, "in (0, 1 / (2 T)] [Hz]");
  rate_alpha_ = 1.0 - std::exp(-2.0 * M_PI * spec_.rate_filter_hz * T);  // as YokeRateEstimator
  // Both yokes get the larger block so that offsets are uniform.
  const int nk = std::max(yokes_[0].nk, yokes_[1].nk);
  const int d = std::max(spec_.pilot.command_delay, spec_.copilot.command_delay);
  m_ = 4 + nk + 2 + d + 2 + chain_;
  n_ = 2 * m_;
  Phi_ = Eigen::MatrixXd::Zero(n_, n_);
  eig_ = Eigen::EigenSolver<Eigen::MatrixXd>(n_);
}

// One yoke's rows of the pair (everything but its coupling-torque row, which needs both yokes).
void CoupledPairModel::fillYoke(int yoke, const YokeLoopSpec& s, const PairPilot& p) {
  const int o = yoke * m_;
  const int nk_max = m_ - (4 + 2 + 2) - chain_ - std::max(spec_.pilot.command_delay, spec_.copilot.command_delay);
  const int ok = o + 4, oy = o + 4 + nk_max, ow = oy + 2;
  const int d_max = m_ - (4 + nk_max + 2 + 2) - chain_;
  const int orate = ow + d_max, oz = orate + 1;
  const StateSpace& ctrl = yokes_[yoke].ctrl;
  const int nk = yokes_[yoke].nk, d = s.command_delay;
  const double T = s.sample_time;

  // Plant ZOH with the pilot attached (as DiscreteYokeLoop::plantZoh with Jy + Jp).
  const double J = s.plant.Jy + p.Jp, Jm = s.plant.Jm, k = s.plant.k, f = s.plant.f;
  Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();
  M(0, 2) = 1.0;
  M(1, 3) = 1.0;
  M(2, 0) = -(k + p.Kp) / J;
  M(2, 1) = k / J;
  M(2, 2) = -(f + p.Dp) / J;
  M(2, 3) = f / J;
  M(3, 0) = k / Jm;
  M(3, 1) = -k / Jm;
  M(3, 2) = f / Jm;
  M(3, 3) = -f / Jm;
  M(3, 4) = 1.0 / Jm;  // C_m
  M *= T;
  const Eigen::Matrix<double, 5, 5> E = M.exp();
  const Eigen::Matrix4d Ap = E.block<4, 4>(0, 0);
  const Eigen::Vector4d Bm = E.block<4, 1>(0, 4);

  // Yref by Tustin (as DiscreteYokeLoop::yrefTustin), input u = C_mes + z (the coupling torque).
  const double Ja = s.internalJa(s.admittance.Ja);
  const double beta = 2.0 / T;
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -s.admittance.Ka / Ja, -s.admittance.Da / Ja;
  const Eigen::Vector2d B(0.0, 1.0 / Ja);
  const Eigen::RowVector2d C(1.0, s.compensation_lead);
  const Eigen::Matrix2d inv = (beta * Eigen::Matrix2d::Identity() - A).inverse();
  const double g = std::sqrt(2.0 * beta);
  const Eigen::Matrix2d Ay = inv * (beta * Eigen::Matrix2d::Identity() + A);
  const Eigen::Vector2d By = g * inv * B;
  const Eigen::RowVector2d Cy = g * C * inv;
  const double Dy = C * inv * B;

  // Rows over the whole pair state: C_mes, theta_ref - theta_y, theta_m, u.
  Eigen::RowVectorXd cmes = Eigen::RowVectorXd::Zero(n_), theta_y = cmes, theta_m = cmes, u = cmes, err = cmes;
  cmes(o + 0) = k;
  cmes(o + 1) = -k;
  theta_y(o + 0) = 1.0;
  theta_m(o + 1) = 1.0;
  u = cmes;
  u(oz) += 1.0;
  err(oy) = Cy(0);  // element-wise: a 2-vector into a dynamic segment trips GCC 12's -Wstringop-overread
  err(oy + 1) = Cy(1);
  err += Dy * u - theta_y;
  // Controller: input (err, theta_m, C_mes); output c = Ck xk + Dk in.
  Eigen::RowVectorXd c = ctrl.D(0, 0) * err + ctrl.D(0, 1) * theta_m + ctrl.D(0, 2) * cmes;
  if (nk) c.segment(ok, nk) += ctrl.C.row(0);

  for (int r = o; r < o + m_; ++r) Phi_.row(r).setZero();
  Phi_.block(o, o, 4, 4) = Ap;
  if (d == 0) Phi_.block(o, 0, 4, n_) += Bm * c;
  else Phi_.block(o, ow + d - 1, 4, 1) += Bm;
  for (int i = 0; i < nk; ++i) {
    Phi_.row(ok + i) = ctrl.B(i, 0) * err + ctrl.B(i, 1) * theta_m + ctrl.B(i, 2) * cmes;
    Phi_.block(ok + i, ok, 1, nk) += ctrl.A.row(i);
  }
  for (int i = 0; i < 2; ++i) {
    Phi_.row(oy + i) = By(i) * u;
    Phi_.block(oy + i, oy, 1, 2) += Ay.row(i);
  }
  if (d > 0) {
    Phi_.row(ow) = c;
    for (int i = 1; i < d; ++i) Phi_(ow + i, ow + i - 1) = 1.0;
  }
  // Rate estimate after sample k + 1: w' = (1 - alpha) w + alpha (theta_y[k+1] - theta_y[k]) / T.
  Phi_.row(orate) = (rate_alpha_ / T) * (Phi_.row(o) - theta_y);
  Phi_(orate, orate) += 1.0 - rate_alpha_;
}

const Eigen::MatrixXd& CoupledPairModel::transition(const LinearCoupling& cp, const PairPilot& pilot,
                                                    const PairPilot& copilot) {
  fillYoke(0, spec_.pilot, pilot);
  fillYoke(1, spec_.copilot, copilot);
  // Coupling torques from sample k, held for the admittance input of sample k + coupling_delay: with delay 1
  // z' = tau(x_k); else tau(x_k) enters a chain of coupling_delay - 1 states after z (the last feeds z).
  const int orate = m_ - 2 - chain_, oz = orate + 1, p = 0, q = m_;
  const int in = chain_ > 0 ? oz + 1 : oz;  // where tau(x_k) goes
  const double kp = spec_.pilot.plant.k, kc = spec_.copilot.plant.k;
  Phi_.row(p + in).setZero();
  Phi_(p + in, q + 0) += cp.pilot_from_copilot_torque * kc;
  Phi_(p + in, q + 1) -= cp.pilot_from_copilot_torque * kc;
  Phi_(p + in, q + 0) += cp.pilot_stiffness;
  Phi_(p + in, p + 0) -= cp.pilot_stiffness;
  Phi_(p + in, q + orate) += cp.pilot_damping;
  Phi_(p + in, p + orate) -= cp.pilot_damping;
  Phi_.row(q + in).setZero();
  Phi_(q + in, p + 0) += cp.copilot_from_pilot_torque * kp;
  Phi_(q + in, p + 1) -= cp.copilot_from_pilot_torque * kp;
  Phi_(q + in, p + 0) += cp.copilot_stiffness;
  Phi_(q + in, q + 0) -= cp.copilot_stiffness;
  Phi_(q + in, p + orate) += cp.copilot_damping;
  Phi_(q + in, q + orate) -= cp.copilot_damping;
  for (int o : {p, q}) {
    if (chain_ == 0) continue;
    // Chain oz+1 (newest) .. oz+chain_ (oldest); z' = the oldest.
    Phi_.row(o + oz).setZero();
    Phi_(o + oz, o + oz + chain_) = 1.0;
    for (int i = 2; i <= chain_; ++i) {
      Phi_.row(o + oz + i).setZero();
      Phi_(o + oz + i, o + oz + i - 1) = 1.0;
    }
  }
  return Phi_;
}

double CoupledPairModel::spectralRadius(const LinearCoupling& c, const PairPilot& pilot, const PairPilot& copilot) {
  const Eigen::MatrixXd& Phi = transition(c, pilot, copilot);
  if (!Phi.allFinite()) return std::numeric_limits<double>::infinity();
  eig_.compute(Phi, false);
  return eig_.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace active_yoke

namespace active_yoke {

CoupledPairStability::CoupledPairStability(const CoupledPairSpec& spec, const PilotEnvelope& e,
                                           const CoupledPairOptions& o)
    : margin_factor_(e.margin_factor), rel_tol_(o.rel_tol) {
  for (int d = spec.coupling_delay; d <= std::max(spec.coupling_delay, spec.max_coupling_delay); ++d) {
    CoupledPairSpec one = spec;
    one.coupling_delay = d;
    models_.emplace_back(one);  // validates the spec (max_coupling_delay too)
  }
  auto nonNegative = [](const char* f, double v, const char* unit) {
    if (!(std::isfinite(v) && v >= 0)) bad(std::string("pilot_envelope.") + f, v, unit);
  };
  nonNegative("Jp_max", e.Jp_max, "a finite number >= 0 [kg.m^2]");
  nonNegative("Kp_max", e.Kp_max, "a finite number >= 0 [N.m/rad]");
  nonNegative("Dp_min", e.Dp_min, "a finite number >= 0 [N.m.s/rad]");
  if (!(std::isfinite(e.Dp_max) && e.Dp_max >= e.Dp_min))
    bad("pilot_envelope.Dp_max", e.Dp_max, "a finite number >= Dp_min [N.m.s/rad]");
  if (!(std::isfinite(e.margin_factor) && e.margin_factor >= 1.0))
    bad("pilot_envelope.margin_factor", e.margin_factor, "a finite number >= 1 [-]");
  if (o.points_per_axis < 2 || o.points_per_axis > 9) bad("points_per_axis", o.points_per_axis, "in [2, 9] [-]");
  if (!(std::isfinite(o.rel_tol) && o.rel_tol > 0 && o.rel_tol < 0.1)) bad("rel_tol", o.rel_tol, "in (0, 0.1) [-]");
  for (double Jp : axis(0.0, e.Jp_max, o.points_per_axis))
    for (double Kp : axis(0.0, e.Kp_max, o.points_per_axis))
      for (double Dp : axis(e.Dp_min, e.Dp_max, o.points_per_axis)) grid_.push_back(PairPilot{Jp, Kp, Dp});
}

double CoupledPairStability::worstSpectralRadius(const LinearCoupling& c) {
  double worst = 0.0;
  for (CoupledPairModel& model : models_)
    for (const PairPilot& a : grid_)
      for (const PairPilot& b : grid_) {
        worst = std::max(worst, model.spectralRadius(c, a, b));
        if (!(worst < 1.0)) return worst;  // one unstable pilot pair (at one delay) decides
      }
  return worst;
}

std::string describeCoupledPairRefusal(const char* mode, const char* name, const char* unit, double value,
                                       double largest, double margin_factor) {
  std::ostringstream os;
  os << name << " = " << value << " " << unit << " is unsafe for the coupled pair (" << mode
     << " mode): with the safety factor " << margin_factor
     << " on the coupling the two-yoke loop is unstable for a pilot of the envelope on the pilot and copilot yokes; ";
  if (largest < 0.0) os << "no " << name << " is safe with the other coupling gains as requested";
  else os << "the largest safe " << name << " is " << largest << " " << unit;
  return os.str();
}

}  // namespace active_yoke
