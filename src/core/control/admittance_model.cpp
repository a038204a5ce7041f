#include "active_yoke/core/control/admittance_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {
// Tustin (trapezoid) matrices of x' = [[0, 1], [-K/J, -D/J]] x + [0, 1/J] u.
void tustin(double J, double D, double K, double T, Eigen::Matrix2d& Phi, Eigen::Vector2d& Gamma) {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -K / J, -D / J;
  const Eigen::Vector2d B(0.0, 1.0 / J);
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  // det(I - A T/2) = 1 + D T/(2 J) + K T^2/(4 J) >= 1 for J > 0, D, K >= 0: never singular.
  const Eigen::Matrix2d M_inv = (I - A * (T / 2.0)).inverse();
  Phi = M_inv * (I + A * (T / 2.0));
  Gamma = M_inv * B * (T / 2.0);
}

std::string complaint(const char* name, double value, const char* allowed) {
  std::ostringstream os;
  os << "admittance." << name << " = " << value << ": must be " << allowed;
  return os.str();
}
}  // namespace

std::optional<std::string> checkAdmittance(const AdmittanceParams& p) {
  if (!(std::isfinite(p.Ja) && p.Ja > 0.0)) return complaint("Ja", p.Ja, "a finite number > 0 [kg.m^2]");
  if (!(std::isfinite(p.Da) && p.Da >= 0.0)) return complaint("Da", p.Da, "a finite number >= 0 [N.m.s/rad]");
  if (!(std::isfinite(p.Ka) && p.Ka >= 0.0)) return complaint("Ka", p.Ka, "a finite number >= 0 [N.m/rad]");
  return std::nullopt;
}

AdmittanceModel::AdmittanceModel(double sample_time, const AdmittanceParams& params)
    : T_(sample_time), params_(params) {
  if (!(std::isfinite(sample_time) && sample_time > 0.0)) {
    std::ostringstream os;
    os << "AdmittanceModel: sample_time = " << sample_time << ": must be a finite period > 0 [s]";
    throw std::invalid_argument(os.str());
  }
  if (auto why = checkAdmittance(params)) throw std::invalid_argument("AdmittanceModel: " + *why);
  recompute();
}

void AdmittanceModel::recompute() { tustin(params_.Ja, params_.Da, params_.Ka, T_, Phi_, Gamma_); }

void AdmittanceModel::setForceLaw(const AdmittanceForce* law) {
  if (law == law_) return;
  // The remembered input is re-expressed for the new law, so the trapezoid does not see a fictitious jump.
  double k = 0.0, d = 0.0;
  const double u = law_ ? u_prev_ - residualInput(0.0, &k, &d) : u_prev_;  // residualInput(u) = u - r
  law_ = law;
  u_prev_ = law_ ? residualInput(u, &k, &d) : u;
}

double AdmittanceModel::residualInput(double torque, double* k, double* d) const {
  const AdmittanceForceValue f = law_->evaluate(x_(0), x_(1));
  if (!(std::isfinite(f.force) && std::isfinite(f.stiffness) && std::isfinite(f.damping))) {
    *k = params_.Ka;  // a broken law: the model's linear spring and damper for this sample
    *d = params_.Da;
    return torque;
  }
  *k = f.stiffness > 0.0 ? f.stiffness : 0.0;
  *d = f.damping > 0.0 ? f.damping : 0.0;
  return torque - (f.force - *k * x_(0) - *d * x_(1));
}

bool AdmittanceModel::setParams(const AdmittanceParams& params) {
  if (checkAdmittance(params)) return false;
  params_ = params;
  recompute();  // the state stays in physical coordinates: nothing else to do for a bumpless change
  return true;
}

void AdmittanceModel::setMode(AdmittanceMode mode) {
  if (mode == AdmittanceMode::kMinimal) x_(1) = 0.0;
  mode_ = mode;
}

void AdmittanceModel::reset(double theta, double omega, double torque) {
  x_(0) = std::isfinite(theta) ? theta : 0.0;
  x_(1) = (std::isfinite(omega) && mode_ == AdmittanceMode::kNormal) ? omega : 0.0;
  u_prev_ = std::isfinite(torque) ? torque : 0.0;
  if (law_) {
    double k = 0.0, d = 0.0;
    u_prev_ = residualInput(u_prev_, &k, &d);
  }
}

double AdmittanceModel::step(double torque) {
  const double u = std::isfinite(torque) ? torque : 0.0;
  if (law_) {
    double k = 0.0, d = 0.0;
    const double v = residualInput(u, &k, &d);
    if (mode_ == AdmittanceMode::kNormal) {
      Eigen::Matrix2d Phi;
      Eigen::Vector2d Gamma;
      tustin(params_.Ja, d, k, T_, Phi, Gamma);  // fixed-size: allocation-free
      x_ = Phi * x_ + Gamma * (u_prev_ + v);
    }
    u_prev_ = v;
    return x_(0);
  }
  if (mode_ == AdmittanceMode::kNormal) x_ = Phi_ * x_ + Gamma_ * (u_prev_ + u);
  // In minimal mode the input is still remembered so that leaving it resumes the trapezoid correctly.
  u_prev_ = u;
  return x_(0);
}

}  // namespace active_yoke
