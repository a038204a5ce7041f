#include "active_yoke/core/identify/identification.h"

#include <cmath>
#include <stdexcept>

#include "active_yoke/core/identify/validation.h"

namespace active_yoke {
namespace {

std::vector<IdentOutput> outputsOf(IdentSetup s) {
  if (s == IdentSetup::kFree) return {IdentOutput::kThetaY, IdentOutput::kThetaM, IdentOutput::kTorque};
  return {IdentOutput::kThetaM, IdentOutput::kTorque};
}

Estimate fromFit(const TwoMassFit& fit, int i) {
  const std::size_t u = static_cast<std::size_t>(i);
  return {fit.params.array()[u], fit.interval95[u][0], fit.interval95[u][1]};
}

}  // namespace

IdentifiedPlant identifyPlant(const std::vector<SetupRecording>& recordings, const TwoMassParams& initial,
                              const IdentificationOptions& o) {
  if (recordings.empty()) throw std::invalid_argument("identifyPlant: no recording");
  if (o.validation_realizations < 0) throw std::invalid_argument("identifyPlant: validation_realizations must be >= 0");
  IdentifiedPlant out;
  std::vector<FrfData> data;
  const SetupRecording* blocked = nullptr;
  for (const SetupRecording& rec : recordings) {
    const std::size_t R = rec.realizations.size();
    if (R < static_cast<std::size_t>(o.validation_realizations) + 1) {
      throw std::invalid_argument("identifyPlant: a set-up needs more realizations than validation_realizations");
    }
    const std::vector<IdentOutput> outs = outputsOf(rec.setup);
    for (const PeriodicRecord& r : rec.realizations) {
      if (r.y.size() != outs.size()) {
        throw std::invalid_argument(std::string("identifyPlant: a ") + (rec.setup == IdentSetup::kFree ? "free" : "blocked") +
                                    " recording needs " + std::to_string(outs.size()) + " output channels");
      }
    }
    SetupResult sr;
    sr.setup = rec.setup;
    sr.outputs = outs;
    const std::vector<PeriodicRecord> est(rec.realizations.begin(),
                                          rec.realizations.end() - o.validation_realizations);
    sr.frf = estimatePeriodicFrf(est, rec.bins, rec.samples_per_period, o.rate_hz, o.skip_periods);
    for (std::size_t c = 0; c < outs.size(); ++c) {
      FrfData d;
      d.setup = rec.setup;
      d.output = outs[c];
      d.omega = sr.frf.omega;
      d.G = sr.frf.channels[c].G;
      d.sigma = sr.frf.channels[c].sigma;
      // A line whose variance came out 0 (a noise-free, distortion-free simulation) still needs a weight.
      for (std::size_t l = 0; l < d.sigma.size(); ++l) {
        d.sigma[l] = std::max(d.sigma[l], 1e-9 * std::abs(d.G[l]) + 1e-300);
      }
      data.push_back(std::move(d));
    }
    if (rec.setup == IdentSetup::kBlocked && !rec.ramp_u.empty()) blocked = &rec;
    out.setups.push_back(std::move(sr));
  }

  TwoMassFitOptions fo;
  fo.sample_time = 1.0 / o.rate_hz;
  fo.delay = o.delay;
  out.dynamic = fitTwoMass(data, initial, fo);
  // Model error: the statistical interval only holds what varies between realizations, not a deterministic
  // mismatch of the model (the Coulomb friction's BLA is only nearly a damper, quantization, the fixture's
  // compliance). With both set-ups the same k, Jm and gain are seen twice, through different physics: the two
  // set-ups fitted alone must agree. Half their difference is added (in quadrature) to the interval of k, Jm and
  // gain, and the largest relative disagreement of those to Jy and f (seen by the free yoke only).
  bool have_free = false, have_blocked = false;
  for (const FrfData& d : data) (d.setup == IdentSetup::kFree ? have_free : have_blocked) = true;
  if (have_free && have_blocked) {
    std::vector<FrfData> free_data, blocked_data;
    for (const FrfData& d : data) (d.setup == IdentSetup::kFree ? free_data : blocked_data).push_back(d);
    const TwoMassFit a = fitTwoMass(free_data, out.dynamic.params, fo);
    const TwoMassFit b = fitTwoMass(blocked_data, out.dynamic.params, fo);
    double rel = 0.0;
    for (int i : {0, 2, 4}) {
      const std::size_t u = static_cast<std::size_t>(i);
      const double half = 0.5 * std::abs(a.params.array()[u] - b.params.array()[u]);
      out.dynamic.model_error[u] = half;
      rel = std::max(rel, half / std::abs(out.dynamic.params.array()[u]));
    }
    for (int i : {1, 3}) {
      const std::size_t u = static_cast<std::size_t>(i);
      out.dynamic.model_error[u] = rel * std::abs(out.dynamic.params.array()[u]);
    }
    const auto p = out.dynamic.params.array();
    for (std::size_t u = 0; u < 5; ++u) {
      out.dynamic.std_dev[u] = std::hypot(out.dynamic.std_dev[u], out.dynamic.model_error[u]);
      out.dynamic.interval95[u] = {p[u] - 1.959964 * out.dynamic.std_dev[u], p[u] + 1.959964 * out.dynamic.std_dev[u]};
    }
  }
  out.k = fromFit(out.dynamic, 0);
  out.f = fromFit(out.dynamic, 1);
  out.Jm = fromFit(out.dynamic, 2);
  out.Jy = fromFit(out.dynamic, 3);

  if (blocked) {
    StaticFitInput in;
    in.u = blocked->ramp_u;
    in.c_mes = blocked->ramp_c_mes;
    in.theta_m = blocked->ramp_theta_m;
    in.rate_hz = o.rate_hz;
    in.delay = o.delay;
    in.f = out.dynamic.params.f;
    in.f_std = out.dynamic.std_dev[1];
    in.batches = o.ramp_cycles;
    in.settle_time = o.ramp_settle_time;
    out.statics = fitStaticTerms(in);
    const StaticFit& s = out.statics;
    out.coulomb_friction = {s.coulomb, s.interval95[1][0], s.interval95[1][1]};
    out.torque_offset = {s.offset, s.interval95[2][0], s.interval95[2][1]};
    out.motor_kt = {s.gain * o.configured_motor_kt, s.interval95[0][0] * o.configured_motor_kt,
                    s.interval95[0][1] * o.configured_motor_kt};
  } else {
    const Estimate g = fromFit(out.dynamic, 4);
    out.motor_kt = {g.value * o.configured_motor_kt, g.low * o.configured_motor_kt, g.high * o.configured_motor_kt};
  }

  // Validation: the model (with the fitted gain and nuisance damping) on the held-out realizations' period
  // averages.
  for (std::size_t si = 0; si < recordings.size(); ++si) {
    const SetupRecording& rec = recordings[si];
    SetupResult& sr = out.setups[si];
    sr.fit_percent.assign(sr.outputs.size(), 0.0);
    sr.vaf.assign(sr.outputs.size(), 0.0);
    if (o.validation_realizations == 0) continue;
    const int n = rec.samples_per_period;
    std::vector<double> fit_sum(sr.outputs.size(), 0.0), vaf_sum(sr.outputs.size(), 0.0);
    for (int v = 0; v < o.validation_realizations; ++v) {
      const PeriodicRecord& r = rec.realizations[rec.realizations.size() - 1 - static_cast<std::size_t>(v)];
      const std::vector<double> u = periodAverage(r.u, n, o.skip_periods);
      if (v == 0) sr.validation_u = u;
      for (std::size_t c = 0; c < sr.outputs.size(); ++c) {
        const std::vector<double> y = periodAverage(r.y[c], n, o.skip_periods);
        double mean = 0.0;
        for (double x : y) mean += x;
        mean /= static_cast<double>(y.size());
        const TwoMassParams p = out.dynamic.params;
        const IdentSetup setup = rec.setup;
        const IdentOutput output = sr.outputs[c];
        const std::vector<double> yhat = periodicResponse(
            [&](double w) { return twoMassResponse(p, setup, output, w, fo.sample_time, o.delay); }, u, o.rate_hz, mean);
        fit_sum[c] += fitPercent(y, yhat);
        vaf_sum[c] += varianceAccountedFor(y, yhat);
        if (v == 0) {
          sr.validation_measured.push_back(y);
          sr.validation_predicted.push_back(yhat);
        }
      }
    }
    for (std::size_t c = 0; c < sr.outputs.size(); ++c) {
      sr.fit_percent[c] = fit_sum[c] / o.validation_realizations;
      sr.vaf[c] = vaf_sum[c] / o.validation_realizations;
    }
  }
  return out;
}

}  // namespace active_yoke
