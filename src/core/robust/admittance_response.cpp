#include "active_yoke/core/robust/admittance_response.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "active_yoke/core/lti/discretization.h"

namespace active_yoke {
namespace {

std::complex<double> at(const StateSpace& s, double w) { return s.frequencyResponse(w)(0, 0); }

StateSpace loopResponse(const YokeLoopSpec& spec, LoopDomain domain) {
  if (domain == LoopDomain::kContinuous) return buildContinuousLoop(spec).pilotToYoke(0.0, 0.0);
  DiscreteYokeLoop loop(spec);
  return loop.pilotToYoke(0.0, 0.0);
}

}  // namespace

AdmittanceResponse admittanceResponse(const YokeLoopSpec& spec, const std::vector<double>& omega, LoopDomain domain,
                                      double maximal_Ja, double band_tol) {
  validate(spec);
  if (!(std::isfinite(maximal_Ja) && maximal_Ja > 0)) {
    std::ostringstream os;
    os << "maximal_Ja = " << maximal_Ja << ": must be a finite number > 0 [kg.m^2]";
    throw std::invalid_argument(os.str());
  }
  PilotImpedance pilot;
  pilot.Kp = spec.pilot_Kp;
  pilot.Dp = spec.pilot_Dp;
  StateSpace plant = yokePlantModel(spec.plant, pilot);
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
  bool in_band = true;
  for (double w : omega) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> ref =
        1.0 / (spec.admittance.Ja * s * s + spec.admittance.Da * s + spec.admittance.Ka);
    r.open_loop.push_back(at(plant, w));
    r.minimal.push_back(at(s_min, w));
    r.maximal.push_back(at(s_max, w));
    r.closed.push_back(at(s_cl, w));
    r.reference.push_back(ref);
    if (in_band && std::abs(r.closed.back() / ref - 1.0) < band_tol)
      r.band_max = w;
    else
      in_band = false;
  }
  return r;
}

}  // namespace active_yoke
