// Validation of an identified model on data the fit did not see (issue 19): the model's periodic steady-state
// response to the measured input of a held-out realization, against the measured output.
#pragma once

#include <complex>
#include <functional>
#include <vector>

namespace active_yoke {

// Fit percentage 100 (1 - ||y - yhat|| / ||y - mean(y)||) (MATLAB's `compare`); 100 is perfect, can be < 0.
double fitPercent(const std::vector<double>& y, const std::vector<double>& yhat);
// Variance accounted for, 100 (1 - var(y - yhat) / var(y)) [%].
double varianceAccountedFor(const std::vector<double>& y, const std::vector<double>& yhat);

// The periodic steady-state output of a linear model G (given as a function of omega [rad/s]) to one period u of
// N samples: yhat = IDFT(G(omega_k) U_k) over every bin 1..N/2 (FFTW), with the DC term of yhat set to
// `mean_output` (a free yoke's position drifts: its DC gain is infinite). Throws on N < 4.
std::vector<double> periodicResponse(const std::function<std::complex<double>(double)>& G, const std::vector<double>& u,
                                     double rate_hz, double mean_output);

// The average of the whole periods of x after skipping `skip` periods of N samples: one period.
std::vector<double> periodAverage(const std::vector<double>& x, int n, int skip);

}  // namespace active_yoke
