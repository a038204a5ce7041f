#include "active_yoke/core/robust/admittance_response.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "active_yoke/core/robust/eigen_balance.h"
#include "active_yoke/core/lti/discretization.h"

namespace active_yoke {
namespace {

std::complex<double> at(const StateSpace& s, double w) { return s.frequencyResponse(w)(0, 0); }

StateSpace loopResponse(const YokeLoopSpec& spec, LoopDomain domain) {
  if (domain == LoopDomain::kContinuous) return buildContinuousLoop(spec).pilotToYoke(0.0, 0.0);
  DiscreteYokeLoop loop(spec);
  return loop.pilotToYoke(0.0, 0.0);
}

void requirePilot(const PilotImpedance& p) {
  auto bad = [](const char* f, double v, const char* unit) {
    std::ostringstream os;
    os << "pilot." << f << " = " << v << ": must be a finite number >= 0 [" << unit << "]";
    throw std::invalid_argument(os.str());
  };
  if (!(std::isfinite(p.Jp) && p.Jp >= 0)) bad("Jp", p.Jp, "kg.m^2");
  if (!(std::isfinite(p.Dp) && p.Dp >= 0)) bad("Dp", p.Dp, "N.m.s/rad");
  if (!(std::isfinite(p.Kp) && p.Kp >= 0)) bad("Kp", p.Kp, "N.m/rad");
}

}  // namespace

FidelityBands fidelityBands(const std::vector<double>& omega, const std::vector<std::complex<double>>& felt,
                            const std::vector<std::complex<double>>& reference, double ratio_tol, double db_tol) {
  if (felt.size() != omega.size() || reference.size() != omega.size())
    throw std::invalid_argument("fidelityBands: omega, felt and reference must have the same length");
  FidelityBands b;
  bool in_ratio = true, in_db = true;
  for (std::size_t i = 0; i < omega.size(); ++i) {
    const std::complex<double> q = felt[i] / reference[i];
    const double e = std::abs(q - 1.0);
    const double db = std::abs(20.0 * std::log10(std::abs(q)));
    if (e > b.max_ratio_error || i == 0) {
      b.max_ratio_error = e;
      b.max_ratio_error_omega = omega[i];
    }
    if (in_ratio && e < ratio_tol)
      b.ratio_band = omega[i];
    else
      in_ratio = false;
    if (in_db && db < db_tol)
      b.db_band = omega[i];
    else
      in_db = false;
  }
  return b;
}

AdmittanceResponse admittanceResponse(const YokeLoopSpec& spec_in, const std::vector<double>& omega, LoopDomain domain,
                                      double maximal_Ja, double band_tol, const PilotImpedance& pilot, double db_tol) {
  validate(spec_in);
  requirePilot(pilot);
  if (!(std::isfinite(maximal_Ja) && maximal_Ja > 0)) {
    std::ostringstream os;
    os << "maximal_Ja = " << maximal_Ja << ": must be a finite number > 0 [kg.m^2]";
    throw std::invalid_argument(os.str());
  }
  YokeLoopSpec spec = spec_in;
  if (pilot.Jp > 0 || pilot.Dp > 0 || pilot.Kp > 0) {
    spec.plant.Jy += pilot.Jp;
    spec.pilot_Kp = pilot.Kp;
    spec.pilot_Dp = pilot.Dp;
  }
  PilotImpedance hand;
  hand.Kp = spec.pilot_Kp;
  hand.Dp = spec.pilot_Dp;
  StateSpace plant = yokePlantModel(spec.plant, hand);
  plant = StateSpace(plant.A, plant.B.col(plant_index::kPilotTorque), plant.C.row(plant_index::kOutThetaY),
                     Eigen::MatrixXd::Zero(1, 1));
  if (domain == LoopDomain::kDiscrete) plant = discretizeZoh(plant, spec.sample_time);

  YokeLoopSpec minimal = spec;
  minimal.use_admittance = false;
  YokeLoopSpec maximal = spec;
  maximal.use_admittance = true;
  maximal.admittance = AdmittanceParams{maximal_Ja, 0.0, 0.0};
  YokeLoopSpec closed = spec;
  closed.use_admittance = true;

  const StateSpace s_min = loopResponse(minimal, domain);
  const StateSpace s_max = loopResponse(maximal, domain);
  const StateSpace s_cl = loopResponse(closed, domain);

  AdmittanceResponse r;
  r.omega = omega;
  // The hand in the reference: the part of its impedance the plant model carries (spec.pilot_Kp/Dp and the
  // added Jp); a spec that shifted plant.Jy itself keeps that as yoke, not hand.
  const double Jp = pilot.Jp, Dp = spec.pilot_Dp, Kp = spec.pilot_Kp;
  for (double w : omega) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> z_ref = spec.admittance.Ja * s * s + spec.admittance.Da * s + spec.admittance.Ka;
    const std::complex<double> z_hand = Jp * s * s + Dp * s + Kp;
    r.open_loop.push_back(at(plant, w));
    r.minimal.push_back(at(s_min, w));
    r.maximal.push_back(at(s_max, w));
    r.closed.push_back(at(s_cl, w));
    r.reference.push_back(1.0 / (z_ref + z_hand));
  }
  const Eigen::VectorXcd ev = balancedEigenvalues(s_cl.A);
  r.closed_stable = domain == LoopDomain::kContinuous ? ev.real().maxCoeff() < 0.0 : ev.cwiseAbs().maxCoeff() < 1.0;
  r.dominant_growth = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    const bool c = domain == LoopDomain::kContinuous;
    const double growth = c ? ev(i).real() : std::log(std::abs(ev(i))) / spec.sample_time;
    if (growth > r.dominant_growth) {
      r.dominant_growth = growth;
      r.dominant_mode_hz = (c ? std::abs(ev(i).imag()) : std::abs(std::arg(ev(i))) / spec.sample_time) / (2.0 * M_PI);
    }
  }
  r.bands = fidelityBands(omega, r.closed, r.reference, band_tol, db_tol);
  r.band_max = r.bands.ratio_band;
  return r;
}

}  // namespace active_yoke
