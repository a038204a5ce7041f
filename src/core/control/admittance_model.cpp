#include "active_yoke/core/control/admittance_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {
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

void AdmittanceModel::recompute() {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -params_.Ka / params_.Ja, -params_.Da / params_.Ja;
  const Eigen::Vector2d B(0.0, 1.0 / params_.Ja);
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  // det(I - A T/2) = 1 + Da T/(2 Ja) + Ka T^2/(4 Ja) >= 1 for every valid parameter set: never singular.
  const Eigen::Matrix2d M_inv = (I - A * (T_ / 2.0)).inverse();
  Phi_ = M_inv * (I + A * (T_ / 2.0));
  Gamma_ = M_inv * B * (T_ / 2.0);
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
}

double AdmittanceModel::step(double torque) {
  const double u = std::isfinite(torque) ? torque : 0.0;
  if (mode_ == AdmittanceMode::kNormal) x_ = Phi_ * x_ + Gamma_ * (u_prev_ + u);
  // In minimal mode the input is still remembered so that leaving it resumes the trapezoid correctly.
  u_prev_ = u;
  return x_(0);
}

}  // namespace active_yoke
