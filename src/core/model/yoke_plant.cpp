#include "active_yoke/core/model/yoke_plant.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {
void require(bool ok, const char* field, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream os;
  os << field << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}
}  // namespace

void validate(const YokePlantParams& p) {
  require(std::isfinite(p.k) && p.k > 0, "plant.k", p.k, "a finite number > 0 [N.m/rad]");
  require(std::isfinite(p.f) && p.f >= 0, "plant.f", p.f, "a finite number >= 0 [N.m.s/rad]");
  require(std::isfinite(p.Jm) && p.Jm > 0, "plant.Jm", p.Jm, "a finite number > 0 [kg.m^2]");
  require(std::isfinite(p.Jy) && p.Jy > 0, "plant.Jy", p.Jy, "a finite number > 0 [kg.m^2]");
  require(std::isfinite(p.gear_ratio) && p.gear_ratio > 0, "plant.gear_ratio", p.gear_ratio, "a finite number > 0 [-]");
}

void validate(const PilotImpedance& p) {
  require(std::isfinite(p.Jp) && p.Jp >= 0, "pilot.Jp", p.Jp, "a finite number >= 0 [kg.m^2]");
  require(std::isfinite(p.Dp) && p.Dp >= 0, "pilot.Dp", p.Dp, "a finite number >= 0 [N.m.s/rad]");
  require(std::isfinite(p.Kp) && p.Kp >= 0, "pilot.Kp", p.Kp, "a finite number >= 0 [N.m/rad]");
}

StateSpace yokePlantModel(const YokePlantParams& p, const PilotImpedance& pilot) {
  validate(p);
  validate(pilot);
  using namespace plant_index;
  const double Jy = p.Jy + pilot.Jp;
  StateSpace s(Eigen::MatrixXd::Zero(4, 4), Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(3, 4),
               Eigen::MatrixXd::Zero(3, 2));
  s.A(kThetaY, kOmegaY) = 1.0;
  s.A(kThetaM, kOmegaM) = 1.0;
  s.A(kOmegaY, kThetaY) = -(p.k + pilot.Kp) / Jy;
  s.A(kOmegaY, kThetaM) = p.k / Jy;
  s.A(kOmegaY, kOmegaY) = -(p.f + pilot.Dp) / Jy;
  s.A(kOmegaY, kOmegaM) = p.f / Jy;
  s.A(kOmegaM, kThetaY) = p.k / p.Jm;
  s.A(kOmegaM, kThetaM) = -p.k / p.Jm;
  s.A(kOmegaM, kOmegaY) = p.f / p.Jm;
  s.A(kOmegaM, kOmegaM) = -p.f / p.Jm;
  s.B(kOmegaY, kPilotTorque) = 1.0 / Jy;
  s.B(kOmegaM, kMotorTorque) = 1.0 / p.Jm;
  s.C(kOutThetaY, kThetaY) = 1.0;
  s.C(kOutThetaM, kThetaM) = 1.0;
  s.C(kOutTorque, kThetaY) = p.k;
  s.C(kOutTorque, kThetaM) = -p.k;
  return s;
}

double freeResonance(const YokePlantParams& p) { return std::sqrt(p.k * (1.0 / p.Jy + 1.0 / p.Jm)); }

}  // namespace active_yoke
