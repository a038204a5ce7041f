// Frequency responses of the yoke admittance theta_y / C_p (Figs. 4 and 12).
#pragma once

#include <complex>
#include <vector>

#include "active_yoke/core/robust/yoke_loop.h"

namespace active_yoke {

struct AdmittanceResponse {
  std::vector<double> omega;                     // [rad/s]
  std::vector<std::complex<double>> open_loop;   // plant alone, C_m = 0 [rad/N.m]
  std::vector<std::complex<double>> minimal;     // inner loop closed, Yref = 0
  std::vector<std::complex<double>> maximal;     // Yref = 1/(Ja_max s^2)
  std::vector<std::complex<double>> closed;      // Yref of spec.admittance
  std::vector<std::complex<double>> reference;   // Yref itself
  double band_max = 0.0;  // largest omega such that |closed/Yref - 1| < band_tol on all grid points below [rad/s]
};

// Evaluates on `omega`, in continuous (with the loop's Pade models) or discrete (z = e^{j omega T}) form.
// maximal_Ja [kg.m^2] > 0 is the inertia of the maximal-admittance curve.
AdmittanceResponse admittanceResponse(const YokeLoopSpec& spec, const std::vector<double>& omega, LoopDomain domain,
                                      double maximal_Ja, double band_tol = 0.1);

}  // namespace active_yoke
