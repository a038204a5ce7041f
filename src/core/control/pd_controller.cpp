#include "active_yoke/core/control/pd_controller.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {
void require(bool ok, const char* name, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream os;
  os << "PdController: " << name << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}
}  // namespace

PdController::PdController(const PdGains& gains, double sample_time, std::string name)
    : gains_(gains), T_(sample_time), name_(std::move(name)) {
  require(std::isfinite(gains.Kp) && gains.Kp >= 0.0, "Kp", gains.Kp, "a finite number >= 0 [N.m/rad]");
  require(std::isfinite(gains.Kv) && gains.Kv >= 0.0, "Kv", gains.Kv, "a finite number >= 0 [N.m.s/rad]");
  require(std::isfinite(gains.tau_v) && gains.tau_v > 0.0, "tau_v", gains.tau_v, "a finite number > 0 [s]");
  require(std::isfinite(sample_time) && sample_time > 0.0, "sample_time", sample_time, "a finite period > 0 [s]");
  // s/(tau s + 1) with s = (2/T)(z - 1)/(z + 1) gives 2 (z - 1) / ((2 tau + T) z - (2 tau - T)).
  const double den = 2.0 * gains.tau_v + sample_time;
  b0_ = 2.0 / den;
  a1_ = (sample_time - 2.0 * gains.tau_v) / den;
}

double PdController::update(const PositionControllerInput& in) {
  if (!(std::isfinite(in.tracking_error) && std::isfinite(in.theta_m))) return 0.0;  // state untouched
  const double rate = b0_ * (in.theta_m - theta_m_prev_) - a1_ * rate_prev_;
  theta_m_prev_ = in.theta_m;
  rate_prev_ = rate;
  return gains_.Kp * in.tracking_error - gains_.Kv * rate;  // C_mes is not used by eq. (2)
}

void PdController::reset() {
  theta_m_prev_ = 0.0;
  rate_prev_ = 0.0;
}

void PdController::seed(const PositionControllerInput& in) {
  theta_m_prev_ = std::isfinite(in.theta_m) ? in.theta_m : 0.0;
  rate_prev_ = 0.0;
}

std::unique_ptr<PositionController> PdController::clone() const { return std::make_unique<PdController>(*this); }

LowFrequencyGains PdController::lowFrequencyGains() const {
  LowFrequencyGains g;
  g.k0[0] = gains_.Kp;
  g.k1[1] = -gains_.Kv;
  return g;
}

}  // namespace active_yoke
