// Frequency responses of the yoke admittance theta_y / C_p (Figs. 4 and 12): the admittance the pilot actually
// feels, measured on the whole loop (plant, inner controller, Yref, hold and delay as the spec models them).
#pragma once

#include <complex>
#include <vector>

#include "active_yoke/core/robust/yoke_loop.h"
#include "active_yoke/core/model/yoke_plant.h"

namespace active_yoke {

// How far the felt admittance follows its reference, from the lowest grid frequency up.
struct FidelityBands {
  double ratio_band = 0.0;  // largest grid omega with |felt/ref - 1| < ratio_tol at every grid point up to it [rad/s]
  double db_band = 0.0;     // same with |20 log10 |felt/ref|| < db_tol (magnitude only, the paper's reading) [rad/s]
  double max_ratio_error = 0.0;        // max over the grid of |felt/ref - 1| [-]
  double max_ratio_error_omega = 0.0;  // where [rad/s]
};
// 0 when the first grid point is already outside; the last grid point when the whole grid is inside.
FidelityBands fidelityBands(const std::vector<double>& omega, const std::vector<std::complex<double>>& felt,
                            const std::vector<std::complex<double>>& reference, double ratio_tol = 0.1,
                            double db_tol = 1.0);

struct AdmittanceResponse {
  std::vector<double> omega;                     // [rad/s]
  std::vector<std::complex<double>> open_loop;   // plant alone (with the pilot), C_m = 0 [rad/N.m]
  std::vector<std::complex<double>> minimal;     // inner loop closed, Yref = 0
  std::vector<std::complex<double>> maximal;     // Yref = 1/(Ja_max s^2)
  std::vector<std::complex<double>> closed;      // Yref of spec.admittance: the felt admittance
  std::vector<std::complex<double>> reference;   // what the pilot should feel: 1/(1/Yref + Zp) [rad/N.m]
  double band_max = 0.0;  // = bands.ratio_band (kept for existing callers) [rad/s]
  FidelityBands bands;
  bool closed_stable = false;  // the loop of `closed` is stable (else its curve is no admittance anyone feels)
  // The closed loop's least damped mode (the one that goes unstable first, or is unstable): its growth rate
  // (continuous: Re s; discrete: ln|z| / T; > 0 unstable) [1/s] and frequency (|Im s| / 2 pi; |arg z| / (2 pi T)) [Hz].
  // What an instability detector must cover (the Fig. 7 clench mode).
  double dominant_growth = 0.0;
  double dominant_mode_hz = 0.0;
};

// Evaluates on `omega`, in continuous (with the loop's Pade models) or discrete (z = e^{j omega T}) form.
// maximal_Ja [kg.m^2] > 0 is the inertia of the maximal-admittance curve. `pilot` is a hand holding the yoke:
// its inertia is added to the yoke (Jy + Jp), its damping and stiffness to the yoke row (they replace
// spec.pilot_Dp / pilot_Kp), and the reference becomes Yref in parallel with the hand, 1/(1/Yref + Zp(s)),
// Zp = Jp s^2 + Dp s + Kp: what a perfect rendering of Yref would feel like with that hand on it. C_p is then
// the pilot's muscle torque.
AdmittanceResponse admittanceResponse(const YokeLoopSpec& spec, const std::vector<double>& omega, LoopDomain domain,
                                      double maximal_Ja, double band_tol = 0.1, const PilotImpedance& pilot = {},
                                      double db_tol = 1.0);

}  // namespace active_yoke
