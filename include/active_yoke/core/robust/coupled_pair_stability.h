// Stability of the coupled pilot/copilot pair: both yokes' exact sampled loops (as DiscreteYokeLoop models one)
// joined by a coupling law, for every pilot of the envelope on EACH yoke. The coupling node asks it about every
// start-up and live coupling request and refuses what is unsafe, with the reason and the largest safe value.
//
// The model, per yoke (the ordering of DiscreteYokeLoop, yoke_loop.h): plant ZOH with the pilot (Jp, Dp, Kp)
// attached, the inner controller as the runtime runs it, Yref by Tustin, the command delay; plus what the pair
// adds: the yoke-rate estimate the coupling node reads (YokeRateEstimator: w += alpha ((theta_k - theta_k-1)/T
// - w)), and the coupling torque computed from sample k entering that yoke's admittance input at sample k + 1
// (the controller adds the torque of cycle k - 1 to state k). The coupling laws in linear form:
//   tau_pilot   = c_pc C_copilot + k_p (theta_c - theta_p) + d_p (w_c - w_p)
//   tau_copilot = c_cp C_pilot   + k_c (theta_p - theta_c) + d_c (w_p - w_c)
// rigid: c = 1, k = sync_stiffness, d = sync_damping on both; spring: c = 0, k = Kc, d = Dc on both;
// priority: only the follower's k = follow_stiffness (its clamp at follow_torque_max is not modelled: the
// linear loop is the worst case of the clamped one near the equilibrium).
//
// "Safe" (with the envelope's safety factor, as SafeImpedanceCheck uses it on Ja):
//   safe(coupling)  <=>  the pair with every coupling stiffness and damping multiplied by margin_factor (the
//                        torque reflection of rigid mode is exact and kept at 1) is stable (spectral
//                        radius < 1) for every pilot pair of the envelope grid (Jp, Kp, Dp each at
//                        points_per_axis points of its range on each yoke, degenerate ranges at one point).
// The largest safe value of a stiffness is found by bisection on that predicate, assuming (as jaLimit does for
// Ja) one stable interval starting at 0. Not for the real-time path (a few ms per evaluation).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "active_yoke/core/model/pilot_envelope.h"
#include "active_yoke/core/robust/yoke_loop.h"

namespace active_yoke {

struct LinearCoupling {
  double pilot_from_copilot_torque = 0.0;  // c_pc [-]
  double copilot_from_pilot_torque = 0.0;  // c_cp [-]
  double pilot_stiffness = 0.0;            // k_p [N.m/rad]
  double pilot_damping = 0.0;              // d_p [N.m.s/rad]
  double copilot_stiffness = 0.0;          // k_c [N.m/rad]
  double copilot_damping = 0.0;            // d_c [N.m.s/rad]
  // The stiffnesses and dampings times factor; the torque reflection (rigid: exactly 1 by construction) is kept.
  LinearCoupling scaled(double factor) const;
};
LinearCoupling rigidLinearCoupling(double sync_stiffness, double sync_damping);
LinearCoupling springLinearCoupling(double Kc, double Dc);
// The follower (the copilot when copilot_follows, else the pilot) is pulled to the master's angle.
LinearCoupling followerLinearCoupling(bool copilot_follows, double follow_stiffness);

struct PairPilot {
  double Jp = 0.0;  // [kg.m^2]
  double Kp = 0.0;  // [N.m/rad]
  double Dp = 0.0;  // [N.m.s/rad]
};

struct CoupledPairSpec {
  YokeLoopSpec pilot, copilot;  // each yoke's loop; pilot_Kp / pilot_Dp are replaced by each PairPilot
  double rate_filter_hz = 100.0;  // the hardware's yoke-rate estimate cutoff (~rate_filter_hz) [Hz]
  // CoupledPairModel: the coupling torque computed from sample k enters the admittance input of sample
  // k + coupling_delay [cycles] (1: lockstep, where the controller waits for exactly the torque of cycle k - 1).
  int coupling_delay = 1;
  // CoupledPairStability: every delay coupling_delay..max_coupling_delay is checked [cycles]. Real time: the controller takes
  // the latest torque up to CouplingTorqueInput::kRealtimeMaxAge (3) cycles old, so the pair must be stable
  // with each of them (a constant delay each; a delay that varies from cycle to cycle is not covered).
  int max_coupling_delay = 1;
};

// The closed pair's transition matrix. Storage is preallocated in the constructor.
class CoupledPairModel {
 public:
  // Throws std::invalid_argument naming the field (a yoke's loop, rate_filter_hz, unequal sample times).
  explicit CoupledPairModel(const CoupledPairSpec& spec);

  const Eigen::MatrixXd& transition(const LinearCoupling& c, const PairPilot& pilot, const PairPilot& copilot);
  double spectralRadius(const LinearCoupling& c, const PairPilot& pilot, const PairPilot& copilot);

  int states() const { return n_; }
  int statesPerYoke() const { return m_; }
  const CoupledPairSpec& spec() const { return spec_; }

 private:
  struct Yoke {
    StateSpace ctrl;
    int nk = 0;
  };
  void fillYoke(int yoke, const YokeLoopSpec& s, const PairPilot& p);

  CoupledPairSpec spec_;
  Yoke yokes_[2];
  int m_ = 0, n_ = 0;
  int chain_ = 0;  // coupling_delay - 1 extra states per yoke: the torques on their way to the admittance input
  double rate_alpha_ = 1.0;
  Eigen::MatrixXd Phi_;
  Eigen::EigenSolver<Eigen::MatrixXd> eig_;
};

struct CoupledPairOptions {
  int points_per_axis = 3;  // envelope grid per pilot parameter and yoke (>= 2: the ends of each range) [-]
  double rel_tol = 1e-3;    // bisection accuracy of a limit, relative [-]
};

class CoupledPairStability {
 public:
  // Throws std::invalid_argument naming a bad envelope or option.
  CoupledPairStability(const CoupledPairSpec& spec, const PilotEnvelope& envelope,
                       const CoupledPairOptions& options = {});

  // Largest spectral radius over the envelope grid on both yokes [-] (< 1: stable for all of it).
  double worstSpectralRadius(const LinearCoupling& c);
  bool stable(const LinearCoupling& c) { return worstSpectralRadius(c) < 1.0; }
  bool safe(const LinearCoupling& c) { return stable(c.scaled(margin_factor_)); }

  // Largest s in [0, s_max] with safe(family(s)); -1 when even family(0) is not safe, s_max when all are.
  template <class Family>
  double largestSafe(Family family, double s_max);

  double marginFactor() const { return margin_factor_; }
  const std::vector<PairPilot>& grid() const { return grid_; }
  const CoupledPairSpec& spec() const { return models_.front().spec(); }

 private:
  std::vector<CoupledPairModel> models_;  // one per coupling delay coupling_delay..max_coupling_delay
  double margin_factor_ = 1.2;
  double rel_tol_ = 1e-3;
  std::vector<PairPilot> grid_;  // per yoke; the pair is checked on grid x grid
};

// The refusal of a requested coupling, or std::nullopt when it is safe. `name` and `unit` describe the gain
// searched (e.g. "Kc", "N.m/rad"), `value` its requested value, `family(s)` the coupling with that gain = s and
// the others as requested, `s_max` the gain's schema bound. E.g. "Kc = 800 N.m/rad is unsafe for the coupled
// pair (spring mode): with the safety factor 1.2 the two-yoke loop is unstable for a pilot of the envelope;
// the largest safe Kc is 412 N.m/rad".
template <class Family>
std::optional<std::string> checkCoupledPair(CoupledPairStability& stability, const char* mode, const char* name,
                                            const char* unit, double value, double s_max, Family family);

// Implementation of the templates.
template <class Family>
double CoupledPairStability::largestSafe(Family family, double s_max) {
  if (!safe(family(0.0))) return -1.0;
  if (safe(family(s_max))) return s_max;
  double lo = 0.0, hi = s_max;
  while (hi - lo > rel_tol_ * std::max(hi, 1e-6)) {
    const double mid = 0.5 * (lo + hi);
    (safe(family(mid)) ? lo : hi) = mid;
  }
  return lo;
}

std::string describeCoupledPairRefusal(const char* mode, const char* name, const char* unit, double value,
                                       double largest, double margin_factor);

template <class Family>
std::optional<std::string> checkCoupledPair(CoupledPairStability& stability, const char* mode, const char* name,
                                            const char* unit, double value, double s_max, Family family) {
  if (stability.safe(family(value))) return std::nullopt;
  const double largest = stability.largestSafe(family, s_max);
  return describeCoupledPairRefusal(mode, name, unit, value, largest, stability.marginFactor());
}

}  // namespace active_yoke
