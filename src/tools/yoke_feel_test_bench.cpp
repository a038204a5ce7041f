// The bench, the reference and the figures of yoke_feel_test (see yoke_feel_test.h).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "active_yoke/core/config/factories.h"
#include "active_yoke/core/config/scenario_config.h"
#include "active_yoke/core/control/control_law.h"
#include "active_yoke/core/coupling/coupling_law.h"
#include "active_yoke/core/feel/coupled_feel_reference.h"
#include "active_yoke/core/hardware/rate_estimator.h"
#include "active_yoke/core/feel/feel_system.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"
#include "yoke_feel_test.h"

namespace active_yoke {
namespace feel_test {
namespace {

constexpr double kLbf = 4.4482216152605;  // [N]

// The rig's commanded position: piecewise linear through knots, then released (the arm lets go) at `release`.
struct Rig {
  std::vector<double> t, theta;
  double release = std::numeric_limits<double>::infinity();
  double Kr = 0.0, Dr = 0.0;

  double position(double s) const {
    if (s <= t.front()) return theta.front();
    for (std::size_t i = 1; i < t.size(); ++i)
      if (s <= t[i]) return theta[i - 1] + (theta[i] - theta[i - 1]) * (s - t[i - 1]) / (t[i] - t[i - 1]);
    return theta.back();
  }
  double rate(double s) const {
    for (std::size_t i = 1; i < t.size(); ++i)
      if (s >= t[i - 1] && s < t[i]) return (theta[i] - theta[i - 1]) / (t[i] - t[i - 1]);
    return 0.0;
  }
  // The force of the arm on the yoke at (theta, omega) [N.m].
  double force(double s, double th, double om) const {
    if (s >= release) return 0.0;
    return Kr * (position(s) - th) + Dr * (rate(s) - om);
  }
  // The same arm as the plant's pilot: impedance (Jp 0, Dr, Kr) to theta = 0 plus the intended torque
  // Kr theta_rig(t) + Dr theta_rig'(t) (ramps and steps), both dropped at the release.
  PilotModel pilot() const {
    PilotModel p;
    std::vector<ImpedanceEvent> events;
    if (std::isfinite(release)) events.push_back({release, 0.0, PilotImpedance{0.0, 0.0, 0.0}});
    p.impedance = PilotImpedanceProfile(PilotImpedance{0.0, Dr, Kr}, events);
    std::vector<TorqueComponent> c;
    if (theta.front() != 0.0) {
      TorqueComponent s;
      s.shape = TorqueShape::kStep;
      s.amplitude = Kr * theta.front();
      c.push_back(s);
    }
    for (std::size_t i = 1; i < t.size(); ++i) {
      const double dth = theta[i] - theta[i - 1], dt = t[i] - t[i - 1];
      if (dth == 0.0) continue;
      TorqueComponent r;
      r.shape = TorqueShape::kRampHold;
      r.t_start = t[i - 1];
      r.ramp_time = dt;
      r.amplitude = Kr * dth;
      c.push_back(r);
      if (Dr > 0.0) {
        TorqueComponent d;
        d.shape = TorqueShape::kStep;
        d.t_start = t[i - 1];
        d.duration = dt;
        d.amplitude = Dr * dth / dt;
        c.push_back(d);
      }
    }
    if (std::isfinite(release) && position(release) != 0.0) {
      TorqueComponent off;
      off.shape = TorqueShape::kStep;
      off.t_start = release;
      off.amplitude = -Kr * position(release);
      c.push_back(off);
    }
    p.torque = PilotTorqueProfile(c);
    return p;
  }
};

struct Trace {
  std::vector<double> t, theta, force;  // truth: yoke angle [rad], rig force [N.m]
  bool diverged = false;
};

using TrimSchedule = std::function<TrimInput(double t)>;

FeelModulation referenceModulation(const FeelProfile& p, double q) {
  FeelModulation m;
  const QScales s = scheduleAt(p.schedule, q);
  m.gradient_scale = s.gradient;
  m.damping_scale = s.damping;
  return m;
}

// The bench: plant + sensors + control law + feel, the rig as the pilot.
Trace bench(const BenchOptions& o, double q, const Rig& rig, double duration, const TrimSchedule& trim = nullptr) {
  YokeConfig yoke = o.yoke;
  if (o.compensation >= 0) yoke.compensate_yoke = o.compensation == 1;
  const PlantSimConfig pc = makePlantSimConfig(yoke);
  YokePlantSim plant(pc, rig.pilot());
  const double T = plant.samplePeriod();
  const ControlLawConfig lc = makeControlLawConfig(yoke);
  const ForceLawParams& f = o.profile.force;
  YokeControlLaw law(makeController(o.controller, T),
                     AdmittanceParams{o.profile.inertia, f.damping, f.gradient.positive.segments[0].slope}, lc);
  FeelSystemConfig fc;
  fc.sample_time = T;
  fc.fallback_on_stale_link = false;
  FeelSystem feel(o.profile, o.profile, fc);
  law.setForceLaw(&feel);
  FeelInputs in;
  in.dynamic_pressure = q;
  in.on_ground = true;  // Part 60's feel tests are ground tests: air-only cues stay off
  Trace tr;
  PlantMeasurement m = plant.measure();
  law.start(m.theta_y, m.theta_m, o.torque_sensor_gain * m.torque_measured);
  const long n = std::lround(duration / T);
  for (long k = 0; k < n; ++k) {
    if (k > 0) m = plant.measure();
    const double t = m.t;
    in.flight_stamp = in.autopilot_stamp = in.trim_stamp = t;
    in.trim = trim ? trim(t) : TrimInput{};
    const double c_mes = o.torque_sensor_gain * m.torque_measured;
    feel.update(t, in, law.admittance().theta(), c_mes);
    ControlLawInput ci;
    ci.theta_y = m.theta_y;
    ci.theta_m = m.theta_m;
    ci.torque_measured = c_mes;
    const ControlLawOutput out = law.step(ci);
    plant.command(out.torque_command);
    tr.t.push_back(t);
    tr.theta.push_back(m.x_true(0));
    tr.force.push_back(rig.force(t, m.x_true(0), m.x_true(2)));
    if (!std::isfinite(m.x_true(0)) || std::abs(m.x_true(0)) > 3.0) {
      tr.diverged = true;
      break;
    }
    plant.advance();
  }
  return tr;
}

// The ideal feel under the same rig: Ja theta'' = C_rig - F(theta, omega), RK4 at 0.1 ms, sampled at 1 ms.
Trace reference(const FeelProfile& p, double q, const Rig& rig, double duration) {
  const FeelModulation m = referenceModulation(p, q);
  const double h = 1e-4, J = p.inertia;
  auto acc = [&](double s, double th, double om) {
    return (rig.force(s, th, om) - evaluateForceLaw(p.force, m, th, om).force) / J;
  };
  Trace tr;
  double th = 0.0, om = 0.0, s = 0.0;
  const long n = std::lround(duration / 1e-3);
  for (long k = 0; k < n; ++k) {
    tr.t.push_back(s);
    tr.theta.push_back(th);
    tr.force.push_back(rig.force(s, th, om));
    for (int i = 0; i < 10; ++i) {
      // The release is a discontinuity of the rig force: step exactly onto it.
      const double a1 = acc(s, th, om);
      const double a2 = acc(s + h / 2, th + h / 2 * om, om + h / 2 * a1);
      const double a3 = acc(s + h / 2, th + h / 2 * (om + h / 2 * a1), om + h / 2 * a2);
      const double a4 = acc(s + h, th + h * (om + h / 2 * a2), om + h * a3);
      th += h / 6 * (om + 2 * (om + h / 2 * a1) + 2 * (om + h / 2 * a2) + (om + h * a3));
      om += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      s = (k * 10 + i + 1) * h;
    }
  }
  return tr;
}

// The ideal pair joined by the spring under the same rig: Ja theta1'' = C_rig - F(theta1, omega1) + tau,
// Ja theta2'' = -F(theta2, omega2) - tau, tau = Kc (theta2 - theta1) + Dc (omega2 - omega1), RK4 at 0.1 ms, sampled
// at 1 ms; the trace's angle is the pilot's yoke's, its force the rig's.
Trace referencePair(const FeelProfile& p, double q, const Rig& rig, double duration, const SpringReference& sp) {
  const FeelModulation m = referenceModulation(p, q);
  const double h = 1e-4, J = p.inertia;
  using State = std::array<double, 4>;  // theta1, omega1, theta2, omega2
  auto deriv = [&](double s, const State& x) {
    const double tau = sp.Kc * (x[2] - x[0]) + sp.Dc * (x[3] - x[1]);
    return State{x[1], (rig.force(s, x[0], x[1]) - evaluateForceLaw(p.force, m, x[0], x[1]).force + tau) / J, x[3],
                 (-evaluateForceLaw(p.force, m, x[2], x[3]).force - tau) / J};
  };
  auto axpy = [](const State& x, double a, const State& d) {
    return State{x[0] + a * d[0], x[1] + a * d[1], x[2] + a * d[2], x[3] + a * d[3]};
  };
  Trace tr;
  State x{0.0, 0.0, 0.0, 0.0};
  double s = 0.0;
  const long n = std::lround(duration / 1e-3);
  for (long k = 0; k < n; ++k) {
    tr.t.push_back(s);
    tr.theta.push_back(x[0]);
    tr.force.push_back(rig.force(s, x[0], x[1]));
    for (int i = 0; i < 10; ++i) {
      const State k1 = deriv(s, x), k2 = deriv(s + h / 2, axpy(x, h / 2, k1)), k3 = deriv(s + h / 2, axpy(x, h / 2, k2)),
                  k4 = deriv(s + h, axpy(x, h, k3));
      for (int j = 0; j < 4; ++j) x[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
      s = (k * 10 + i + 1) * h;
    }
  }
  return tr;
}

// The least-squares slope of the pair's derived static force (no friction: the gradients are the mean of both
// directions) against the pilot's yoke's angle over [x0, x1].
double springSlope(const FeelProfile& p, double q, const SpringReference& sp, double x0, double x1) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i <= 50; ++i) {
    const double x = x0 + (x1 - x0) * i / 50.0;
    const double y = springCoupledStatic(p, p, q, sp.Kc, x, 0.0).force;
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Static force of the ideal law at theta, moving away from the neutral (friction at its Coulomb level).
double staticForce(const FeelProfile& p, double q, double theta) {
  const FeelModulation m = referenceModulation(p, q);
  return evaluateForceLaw(p.force, m, theta, 0.0).force + (theta >= 0 ? 1.0 : -1.0) * p.force.friction.force;
}

TestItem item(const std::string& name, double measured, double reference, double tolerance, const std::string& unit) {
  TestItem i{name, measured, reference, tolerance, unit, false};
  i.pass = std::isfinite(measured) && std::abs(measured - reference) <= tolerance;
  return i;
}

// The force on one branch [i0, i1) where theta first passes x (moving in the sense of `dir`), interpolated.
double forceAt(const Trace& tr, std::size_t i0, std::size_t i1, double x, double dir) {
  for (std::size_t i = i0 + 1; i < i1; ++i) {
    const double a = dir * (tr.theta[i - 1] - x), b = dir * (tr.theta[i] - x);
    if (a < 0.0 && b >= 0.0) {
      const double w = a / (a - b);
      return tr.force[i - 1] + w * (tr.force[i] - tr.force[i - 1]);
    }
  }
  return std::nan("");
}

// Least-squares slope dF/dtheta of the samples of [i0, i1) with theta in [lo, hi].
double slope(const Trace& tr, std::size_t i0, std::size_t i1, double lo, double hi) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    const double x = tr.theta[i], y = tr.force[i];
    if (x < lo || x > hi) continue;
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  if (n < 10) return std::nan("");
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::size_t indexAt(const Trace& tr, double t) {
  return std::min(tr.t.size(), static_cast<std::size_t>(std::max(0.0, std::round(t / 1e-3))));
}

struct FreeResponse {
  double Ad = 0.0, final = 0.0;
  std::vector<double> zeros;   // zero crossings of theta - final after the release [s from release]
  std::vector<double> peaks;   // |overshoot| between successive crossings, as a fraction of Ad [-]
  double t09 = std::nan(""), t01 = std::nan("");  // first time |theta - final| <= 0.9 Ad, 0.1 Ad
};

FreeResponse analyse(const Trace& tr, double t_release) {
  FreeResponse r;
  const std::size_t i0 = indexAt(tr, t_release), n = tr.t.size();
  const std::size_t tail = std::max<std::size_t>(n - (n - i0) / 10, i0 + 1);
  double sum = 0.0;
  for (std::size_t i = tail; i < n; ++i) sum += tr.theta[i];
  r.final = sum / static_cast<double>(n - tail);
  r.Ad = tr.theta[i0] - r.final;
  const double s = r.Ad >= 0.0 ? 1.0 : -1.0, A = std::abs(r.Ad);
  double peak = 0.0;
  for (std::size_t i = i0 + 1; i < n; ++i) {
    const double y0 = s * (tr.theta[i - 1] - r.final), y1 = s * (tr.theta[i] - r.final);
    const double t = tr.t[i] - t_release;
    if (std::isnan(r.t09) && y1 <= 0.9 * A) r.t09 = t;
    if (std::isnan(r.t01) && std::abs(y1) <= 0.1 * A) r.t01 = t;
    if ((y0 > 0.0) != (y1 > 0.0)) {
      if (!r.zeros.empty()) r.peaks.push_back(peak / A);
      r.zeros.push_back(tr.t[i - 1] - t_release + 1e-3 * y0 / (y0 - y1));
      peak = 0.0;
    }
    if (!r.zeros.empty()) peak = std::max(peak, std::abs(y1));
  }
  if (!r.zeros.empty()) r.peaks.push_back(peak / A);
  return r;
}

Curve curve(const std::string& name, const Trace& tr, std::size_t i0, std::size_t i1, bool vs_theta, double t0,
            std::size_t max_points = 1500) {
  Curve c{name, {}, {}};
  const std::size_t step = std::max<std::size_t>(1, (i1 - i0) / max_points);
  for (std::size_t i = i0; i < i1; i += step) {
    c.x.push_back(vs_theta ? tr.theta[i] : tr.t[i] - t0);
    c.y.push_back(vs_theta ? tr.force[i] : tr.theta[i]);
  }
  return c;
}


Rig rigOf(const Plan& plan, const Segment& seg) {
  Rig r;
  r.t = seg.t;
  r.theta = seg.theta;
  r.release = seg.release;
  r.Kr = seg.attached ? plan.Kr : 0.0;
  r.Dr = seg.attached ? plan.Dr : 0.0;
  return r;
}

TrimSchedule trimOf(const Segment& seg) {
  if (seg.trim == 0) return nullptr;
  return [seg](double t) {
    TrimInput in;
    if (t >= seg.trim_on && t < seg.trim_off) in.command = seg.trim > 0 ? TrimCommand::kUp : TrimCommand::kDown;
    return in;
  };
}

using Measure = std::function<Trace(const Segment&)>;

// Every test of the plan: `measure` flies a segment (from rest, its clock from 0) and returns its trace.
Report analyse(const FeelProfile& p, const Plan& plan, const Measure& measure, const SpringReference* spring = nullptr) {
  const auto referenceOf = [&](const Rig& rig, double duration) {
    return spring ? referencePair(p, plan.q, rig, duration, *spring) : reference(p, plan.q, rig, duration);
  };
  Report rep;
  rep.profile = profileName(p);
  const double q = plan.q;
  rep.q = q;
  const double breakout_tol = 2.0 * kLbf * p.lever_arm, force_floor = 5.0 * kLbf * p.lever_arm;
  const double A = p.travel;
  const double K1 = scheduleAt(p.schedule, q).gradient * p.force.gradient.positive.segments[0].slope;

  for (const Segment& seg : plan.segments) {
    const Rig rig = rigOf(plan, seg);
    if (seg.test == "static") {
      // ---- static: one slow uninterrupted sweep 0 -> +travel -> -travel -> 0 (Part 60 A 2.a.1) ----
      const Trace mb = measure(seg), rb = referenceOf(rig, seg.duration);
      rep.diverged = rep.diverged || mb.diverged;
      const std::size_t b0 = indexAt(mb, seg.t[1]), b1 = indexAt(mb, seg.t[2]),
                        b2 = indexAt(mb, 0.5 * (seg.t[2] + seg.t[3])), b3 = indexAt(mb, seg.t[3]),
                        b4 = std::min(indexAt(mb, seg.t[4]), mb.t.size());
      auto branches = [&](const Trace& tr, int which) -> std::pair<std::size_t, std::size_t> {
        const std::size_t e[] = {b0, b1, b2, b3, std::min(b4, tr.t.size())};
        return {std::min(e[which], tr.t.size()), std::min(e[which + 1], tr.t.size())};
      };
      rep.curves.push_back(curve("sweep_measured", mb, b0, std::min(b4, mb.t.size()), true, 0.0));
      rep.curves.push_back(curve("sweep_reference", rb, b0, b4, true, 0.0));
      const double xb = std::max(3.0 * p.force.breakout.width, 0.01);
      for (int side = 0; side < 2; ++side) {
        const double dir = side == 0 ? 1.0 : -1.0;
        const char* tag = side == 0 ? "positive" : "negative";
        // Outgoing branch: 0 -> +A is branch 0, 0 -> -A is branch 2; returning: 1 (+A -> 0) and 3 (-A -> 0).
        const auto out_m = branches(mb, side == 0 ? 0 : 2), out_r = branches(rb, side == 0 ? 0 : 2);
        const auto ret_m = branches(mb, side == 0 ? 1 : 3), ret_r = branches(rb, side == 0 ? 1 : 3);
        rep.tests.push_back(item(std::string("static.breakout_") + tag,
                                 std::abs(forceAt(mb, out_m.first, out_m.second, dir * xb, dir)),
                                 std::abs(forceAt(rb, out_r.first, out_r.second, dir * xb, dir)), breakout_tol, "N.m"));
        // Gradient per segment within the swept travel, away from the breakout and the segment's ends.
        const GradientSide& gs = side == 0 ? p.force.gradient.positive : p.force.gradient.negative;
        const double scale = scheduleAt(p.schedule, q).gradient;
        double start = 0.0;
        for (std::size_t i = 0; i < gs.count; ++i) {
          const double end = (i + 1 == gs.count) ? 1e9 : std::abs(gs.segments[i].to);
          const double a = std::max(start, 2.0 * xb), b = std::min(end, 0.95 * A);
          start = end;
          const double len = b - a;
          if (len < 0.03) continue;
          const double lo = a + 0.15 * len, hi = b - 0.15 * len;
          const double x0 = side == 0 ? lo : -hi, x1 = side == 0 ? hi : -lo;
          const double s_out = slope(mb, out_m.first, out_m.second, x0, x1),
                       s_ret = slope(mb, ret_m.first, ret_m.second, x0, x1);
          const double ref = spring ? springSlope(p, q, *spring, x0, x1) : scale * gs.segments[i].slope;
          rep.tests.push_back(item(std::string("static.gradient_") + tag + "[" + std::to_string(i) + "]",
                                   0.5 * (s_out + s_ret), ref, 0.1 * ref, "N.m/rad"));
        }
        const double fm = forceAt(mb, out_m.first, out_m.second, dir * 0.95 * A, dir);
        const double fr = forceAt(rb, out_r.first, out_r.second, dir * 0.95 * A, dir);
        rep.tests.push_back(item(std::string("static.force_at_") + tag + "_travel", std::abs(fm), std::abs(fr),
                                 std::max(0.1 * std::abs(fr), force_floor), "N.m"));
        // Friction as the hysteresis width at half travel: outgoing minus returning force.
        const double hm = std::abs(forceAt(mb, out_m.first, out_m.second, dir * 0.5 * A, dir) -
                                   forceAt(mb, ret_m.first, ret_m.second, dir * 0.5 * A, -dir));
        const double hr = std::abs(forceAt(rb, out_r.first, out_r.second, dir * 0.5 * A, dir) -
                                   forceAt(rb, ret_r.first, ret_r.second, dir * 0.5 * A, -dir));
        rep.tests.push_back(item(std::string("static.hysteresis_") + tag, hm, hr, breakout_tol, "N.m"));
      }
    } else if (seg.test == "moderate" || seg.test == "rapid") {
      // ---- moderate and rapid sweeps (Part 60 A 2.a, "moderate and rapid sweeps"): the same stop-to-stop path
      // in less time; the yoke's inertia and damping now show in the force, so the reference is the ideal feel
      // under the same rig (dynamics included): the peak force each way, +-max(10 %, 5 lbf x lever arm) ----
      const Trace ms = measure(seg), rs = referenceOf(rig, seg.duration);
      rep.diverged = rep.diverged || ms.diverged;
      const std::size_t i0 = indexAt(ms, seg.t[1]), i1 = std::min(indexAt(ms, seg.t[4]), ms.t.size());
      const std::size_t j1 = std::min(indexAt(rs, seg.t[4]), rs.t.size());
      rep.curves.push_back(curve("sweep_" + seg.test + "_measured", ms, i0, i1, true, 0.0));
      rep.curves.push_back(curve("sweep_" + seg.test + "_reference", rs, i0, j1, true, 0.0));
      for (int side = 0; side < 2; ++side) {
        const double dir = side == 0 ? 1.0 : -1.0;
        double fm = 0.0, fr = 0.0;
        for (std::size_t i = i0; i < i1; ++i) fm = std::max(fm, dir * ms.force[i]);
        for (std::size_t i = i0; i < j1; ++i) fr = std::max(fr, dir * rs.force[i]);
        rep.tests.push_back(item("sweep_" + seg.test + ".peak_force_" + (side == 0 ? "positive" : "negative"), fm, fr,
                                 std::max(0.1 * fr, force_floor), "N.m"));
      }
    } else if (seg.test.rfind("release_", 0) == 0) {
      // ---- dynamic: free release from 40 % of travel (Part 60 A 2.b, Att. 2) ----
      const std::string tag = seg.test.substr(8);
      const Trace md = measure(seg), rd = referenceOf(rig, seg.duration);
      rep.diverged = rep.diverged || md.diverged;
      const std::size_t ir = indexAt(md, seg.release);
      rep.curves.push_back(curve("release_" + tag + "_measured", md, ir, md.t.size(), false, seg.release));
      rep.curves.push_back(curve("release_" + tag + "_reference", rd, ir, rd.t.size(), false, seg.release));
      const FreeResponse fm = analyse(md, seg.release), fr = analyse(rd, seg.release);
      const std::string pre = "dynamic_" + tag + ".";
      const bool underdamped = fr.peaks.size() >= 1 && fr.peaks[0] > 0.05;
      if (!underdamped) {
        rep.tests.push_back(item(pre + "t_0.9_to_0.1", fm.t01 - fm.t09, fr.t01 - fr.t09, 0.1 * (fr.t01 - fr.t09), "s"));
        continue;
      }
      const double t0m = fm.zeros.empty() ? std::nan("") : fm.zeros[0] - fm.t09;
      rep.tests.push_back(item(pre + "t_0.9_to_first_zero", t0m, fr.zeros[0] - fr.t09, 0.1 * (fr.zeros[0] - fr.t09), "s"));
      for (std::size_t n = 0; n < 3 && 2 * n + 2 < fr.zeros.size(); ++n) {
        const double pr = fr.zeros[2 * n + 2] - fr.zeros[2 * n];
        const double pm = 2 * n + 2 < fm.zeros.size() ? fm.zeros[2 * n + 2] - fm.zeros[2 * n] : std::nan("");
        rep.tests.push_back(item(pre + "P" + std::to_string(n), pm, pr, 0.1 * (n + 1) * pr, "s"));
      }
      rep.tests.push_back(item(pre + "A1", fm.peaks.empty() ? std::nan("") : fm.peaks[0], fr.peaks[0],
                               0.1 * fr.peaks[0], "fraction of Ad"));
      auto overshoots = [](const FreeResponse& f) {
        int c = 0;
        for (double a : f.peaks) c += a > 0.05;
        return static_cast<double>(c);
      };
      rep.tests.push_back(item(pre + "overshoots_above_5pct", overshoots(fm), overshoots(fr), 1.0, "-"));
    } else if (seg.test == "trim_up" || seg.test == "trim_down") {
      // ---- trim rate (Part 60 A 2.a.7), the yoke free: it follows the neutral; fitted over the last 40 % ----
      const Trace tt = measure(seg);
      rep.diverged = rep.diverged || tt.diverged;
      if (tt.t.size() < 2) {
        rep.diverged = true;
        continue;
      }
      const double span = seg.trim_off - seg.trim_on;
      const std::size_t i0 = indexAt(tt, seg.trim_on + 0.6 * span), i1 = std::min(indexAt(tt, seg.trim_off), tt.t.size() - 1);
      const double rate = (tt.theta[i1] - tt.theta[i0]) / (tt.t[i1] - tt.t[i0]);
      rep.tests.push_back(item(seg.test == "trim_up" ? "trim_rate_up" : "trim_rate_down", seg.trim * rate, p.trim.rate,
                               0.1 * p.trim.rate, "rad/s"));
    }
  }
  (void)K1;
  rep.pass = !rep.diverged && !rep.tests.empty() &&
             std::all_of(rep.tests.begin(), rep.tests.end(), [](const TestItem& i) { return i.pass; });
  return rep;
}

}  // namespace

Plan makePlan(const BenchOptions& o, const std::vector<std::string>& tests) {
  const FeelProfile& p = o.profile;
  Plan plan;
  plan.q = o.q >= 0.0 ? o.q : p.schedule.q_default;
  plan.Kr = o.rig_stiffness;
  plan.Dr = o.rig_damping;
  const double q = plan.q, Kr = plan.Kr;
  auto wanted = [&](const std::string& k) { return tests.empty() || std::find(tests.begin(), tests.end(), k) != tests.end(); };
  const double settle = o.settle;  // fade-in and the q filter
  const double A = p.travel;
  // The force the rig holds at theta (the pilot's yoke): the yoke's own, or the spring-coupled pair's.
  const auto holding = [&](double th) {
    return o.spring_stiffness > 0.0 ? springCoupledStatic(p, p, q, o.spring_stiffness, th, th >= 0 ? 1.0 : -1.0).force
                                    : staticForce(p, q, th);
  };
  const double Rp = A + holding(A) / Kr, Rn = -A + holding(-A) / Kr;
  const double K1 = scheduleAt(p.schedule, q).gradient * p.force.gradient.positive.segments[0].slope;
  double at = 0.0;
  auto add = [&](Segment s) {
    s.start = at;
    at += s.duration;
    plan.segments.push_back(std::move(s));
  };
  auto sweep = [&](const std::string& name, double period) {
    Segment s;
    s.test = name;
    s.t = {0.0, settle, settle + period / 4, settle + 3 * period / 4, settle + period, settle + period + 1.0};
    s.theta = {0.0, 0.0, Rp, Rn, 0.0, 0.0};
    s.duration = settle + period + 1.0;
    add(s);
  };
  // Slow enough to be quasi-static: 40 periods of the yoke on the rig per sweep at least (sweep_periods).
  if (wanted("static")) sweep("static", std::max(o.sweep_time, o.sweep_periods * 2.0 * M_PI / std::sqrt((K1 + Kr) / p.inertia)));
  if (wanted("moderate")) sweep("moderate", o.moderate_sweep_time);
  if (wanted("rapid")) sweep("rapid", o.rapid_sweep_time);
  const double wn = std::sqrt(std::max(K1, 1e-3) / p.inertia);
  const double record = o.release_record > 0.0 ? o.release_record : std::min(60.0, std::max(8.0, 5.0 * 2.0 * M_PI / wn));
  for (int side = 0; side < 2; ++side) {
    const std::string name = side == 0 ? "release_positive" : "release_negative";
    if (!wanted(name)) continue;
    const double th0 = (side == 0 ? 1.0 : -1.0) * 0.4 * A;
    const double R = th0 + holding(th0) / Kr;
    Segment s;
    s.test = name;
    s.t = {0.0, settle, settle + 1.5, settle + 3.5};
    s.theta = {0.0, 0.0, R, R};
    s.release = settle + 3.5;
    s.duration = s.release + record;
    add(s);
  }
  for (int side = 0; side < 2; ++side) {
    const std::string name = side == 0 ? "trim_up" : "trim_down";
    if (!wanted(name)) continue;
    // Long enough for the yoke's lag behind the moving neutral to settle (6 decay times 2 Ja / D of the free
    // yoke), short of the trim range; the rate is fitted over the last 40 %.
    const double D = scheduleAt(p.schedule, q).damping * p.force.damping + p.force.friction.maxDamping();
    const double span = std::min(std::max(4.0, 6.0 * 2.0 * p.inertia / std::max(D, 1e-3)),
                                 0.9 * std::min(p.trim.neutral_max, -p.trim.neutral_min) / p.trim.rate);
    Segment s;
    s.test = name;
    s.t = {0.0, 1.0};
    s.theta = {0.0, 0.0};
    s.attached = false;
    s.trim = side == 0 ? 1 : -1;
    s.trim_on = settle;
    s.trim_off = settle + span;
    s.duration = s.trim_off + 1.0;
    add(s);
  }
  return plan;
}

Report run(const BenchOptions& o) {
  const Plan plan = makePlan(o);
  return analyse(o.profile, plan,
                 [&](const Segment& seg) { return bench(o, plan.q, rigOf(plan, seg), seg.duration, trimOf(seg)); });
}

Recording readRecordingCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot be read");
  Recording r;
  std::string line;
  std::getline(f, line);  // header
  std::size_t n = 1;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty()) continue;
    double v[4];
    std::istringstream is(line);
    for (double& x : v) {
      std::string cell;
      if (!std::getline(is, cell, ',')) throw std::runtime_error(path + ":" + std::to_string(n) + ": needs 4 columns t,theta,omega,torque");
      x = std::stod(cell);
    }
    if (!r.t.empty() && !(v[0] > r.t.back())) continue;  // a repeated cycle (lockstep re-sends cycle 0)
    r.t.push_back(v[0]);
    r.theta.push_back(v[1]);
    r.omega.push_back(v[2]);
    r.torque.push_back(v[3]);
  }
  if (r.t.size() < 2) throw std::runtime_error(path + ": fewer than 2 samples");
  return r;
}

Report analyseRecording(const FeelProfile& profile_in, const Plan& plan, const Recording& rec, ForceSource force,
                        const Recording* force_rec, double reference_inertia, const SpringReference* spring) {
  if (spring && !(std::isfinite(spring->Kc) && spring->Kc > 0.0 && std::isfinite(spring->Dc) && spring->Dc >= 0.0))
    throw std::invalid_argument("the spring coupling's Kc = " + std::to_string(spring->Kc) + " [N.m/rad] must be > 0, Dc = " +
                                std::to_string(spring->Dc) + " [N.m.s/rad] >= 0");
  FeelProfile profile = profile_in;
  if (reference_inertia > 0.0) profile.inertia = reference_inertia;
  const Recording& frec = force_rec ? *force_rec : rec;
  const Measure measure = [&](const Segment& seg) {
    Trace tr;
    const Rig rig = rigOf(plan, seg);
    const double t0 = plan.lead + seg.start;
    const long n = std::lround(seg.duration / 1e-3);
    std::size_t j = 0, jf = 0;
    // Linear interpolation of recording r at time t, its cursor moving forward; false if r does not cover t.
    auto sample = [&](const Recording& r, std::size_t& c, double t, double* th, double* om, double* tq) {
      while (c + 1 < r.t.size() && r.t[c + 1] < t - 1e-9) ++c;
      if (c + 1 >= r.t.size() || r.t[c] > t + 1e-9) return false;
      if (r.t[c + 1] - r.t[c] > 5e-3 + 1e-9)
        throw std::runtime_error("the recording has a gap of " + std::to_string(r.t[c + 1] - r.t[c]) + " s at t = " +
                                 std::to_string(r.t[c]) + " s (every 1 ms sample is needed)");
      const double w = std::clamp((t - r.t[c]) / (r.t[c + 1] - r.t[c]), 0.0, 1.0);
      *th = r.theta[c] + w * (r.theta[c + 1] - r.theta[c]);
      *om = r.omega[c] + w * (r.omega[c + 1] - r.omega[c]);
      *tq = r.torque[c] + w * (r.torque[c + 1] - r.torque[c]);
      return true;
    };
    for (long k = 0; k < n; ++k) {
      const double s = k * 1e-3, t = t0 + s;
      double th, om, tq, fth, fom, ftq;
      if (!sample(rec, j, t, &th, &om, &tq) || !sample(frec, jf, t, &fth, &fom, &ftq)) {
        tr.diverged = true;  // the recording does not cover the segment
        break;
      }
      tr.t.push_back(s);
      tr.theta.push_back(th);
      tr.force.push_back(force == ForceSource::kRig ? rig.force(s, fth, fom) : ftq);
      if (!std::isfinite(th) || std::abs(th) > 3.0) {
        tr.diverged = true;
        break;
      }
    }
    return tr;
  };
  return analyse(profile, plan, measure, spring);
}

Recording flyScenarioOnCore(const BenchOptions& o, const Plan& plan, const std::string& scenario_file) {
  const ScenarioConfig scenario = loadScenarioConfig(scenario_file);
  YokeConfig yoke = o.yoke;
  if (o.compensation >= 0) yoke.compensate_yoke = o.compensation == 1;
  YokePlantSim plant(makeScenarioPlantSimConfig(yoke, scenario), scenario.pilot);
  const double T = plant.samplePeriod();
  const ForceLawParams& f = o.profile.force;
  YokeControlLaw law(makeController(o.controller, T),
                     AdmittanceParams{o.profile.inertia, f.damping, f.gradient.positive.segments[0].slope},
                     makeControlLawConfig(yoke));
  FeelSystemConfig fc;
  fc.sample_time = T;
  fc.fallback_on_stale_link = false;
  FeelSystem feel(o.profile, o.profile, fc);
  law.setForceLaw(&feel);
  FeelInputs in;
  in.dynamic_pressure = plan.q;
  in.on_ground = true;
  Recording rec;
  PlantMeasurement m = plant.measure();
  law.start(m.theta_y, m.theta_m, m.torque_measured);
  const long n = std::lround(plan.end() / T) + 1;
  for (long k = 0; k < n; ++k) {
    if (k > 0) m = plant.measure();
    const double t = m.t;
    in.flight_stamp = in.autopilot_stamp = in.trim_stamp = t;
    in.trim = TrimInput{};
    for (const Segment& s : plan.segments) {
      const double t0 = plan.lead + s.start;
      if (s.trim != 0 && t >= t0 + s.trim_on && t < t0 + s.trim_off)
        in.trim.command = s.trim > 0 ? TrimCommand::kUp : TrimCommand::kDown;
    }
    feel.update(t, in, law.admittance().theta(), m.torque_measured);
    ControlLawInput ci;
    ci.theta_y = m.theta_y;
    ci.theta_m = m.theta_m;
    ci.torque_measured = m.torque_measured;
    plant.command(law.step(ci).torque_command);
    rec.t.push_back(t);
    rec.theta.push_back(m.x_true(0));
    rec.omega.push_back(m.x_true(2));
    rec.torque.push_back(m.torque_measured);
    if (!std::isfinite(m.x_true(0)) || std::abs(m.x_true(0)) > 3.0) break;
    plant.advance();
  }
  return rec;
}

std::array<Recording, 2> flySpringPairOnCore(const BenchOptions& o, const Plan& plan, const std::string& scenario_file,
                                             double Kc, double Dc) {
  const ScenarioConfig scenario = loadScenarioConfig(scenario_file);
  YokeConfig yoke = o.yoke;
  if (o.compensation >= 0) yoke.compensate_yoke = o.compensation == 1;
  PilotModel hands_off;
  hands_off.impedance = PilotImpedanceProfile(PilotImpedance{0.0, 0.0, 0.0}, {});
  YokePlantSim plants[2] = {YokePlantSim(makeScenarioPlantSimConfig(yoke, scenario), scenario.pilot),
                            YokePlantSim(makeScenarioPlantSimConfig(yoke, scenario), hands_off)};
  const double T = plants[0].samplePeriod();
  const ForceLawParams& f = o.profile.force;
  auto makeLaw = [&] {
    return YokeControlLaw(makeController(o.controller, T),
                          AdmittanceParams{o.profile.inertia, f.damping, f.gradient.positive.segments[0].slope},
                          makeControlLawConfig(yoke));
  };
  YokeControlLaw laws[2] = {makeLaw(), makeLaw()};
  FeelSystemConfig fc;
  fc.sample_time = T;
  fc.fallback_on_stale_link = false;
  FeelSystem feels[2] = {FeelSystem(o.profile, o.profile, fc), FeelSystem(o.profile, o.profile, fc)};
  for (int i = 0; i < 2; ++i) laws[i].setForceLaw(&feels[i]);
  // The hardware node's rate estimate, as the coupling node reads hw/state.
  YokeRateEstimator rates[2] = {YokeRateEstimator(T, 100.0), YokeRateEstimator(T, 100.0)};
  CouplingLawConfig cc;
  cc.sample_time = T;
  cc.gains.Kc = Kc;
  cc.gains.Dc = Dc;
  CouplingLaw coupling(cc);
  coupling.setMode(CouplingMode::kSpring);
  FeelInputs in;
  in.dynamic_pressure = plan.q;
  in.on_ground = true;
  std::array<Recording, 2> rec;
  PlantMeasurement m[2];
  double tau[2] = {0.0, 0.0};  // the coupling's answer to cycle k - 1, used at cycle k (lockstep)
  const long n = std::lround(plan.end() / T) + 1;
  for (long k = 0; k < n; ++k) {
    CouplingYokeInput ci[2];
    for (int i = 0; i < 2; ++i) {
      m[i] = plants[i].measure();
      if (k == 0) laws[i].start(m[i].theta_y, m[i].theta_m, m[i].torque_measured);
      const double t = m[i].t;
      in.flight_stamp = in.autopilot_stamp = in.trim_stamp = t;
      in.trim = TrimInput{};
      for (const Segment& sg : plan.segments) {
        const double t0 = plan.lead + sg.start;
        if (sg.trim != 0 && t >= t0 + sg.trim_on && t < t0 + sg.trim_off)
          in.trim.command = sg.trim > 0 ? TrimCommand::kUp : TrimCommand::kDown;
      }
      feels[i].update(t, in, laws[i].admittance().theta(), m[i].torque_measured);
      ControlLawInput li;
      li.theta_y = m[i].theta_y;
      li.theta_m = m[i].theta_m;
      li.torque_measured = m[i].torque_measured;
      li.external_torque = tau[i];
      plants[i].command(laws[i].step(li).torque_command);
      ci[i].theta_y = m[i].theta_y;
      ci[i].omega_y = rates[i].update(m[i].theta_y);
      ci[i].torque_measured = m[i].torque_measured;
      ci[i].fresh = true;
      rec[i].t.push_back(t);
      rec[i].theta.push_back(m[i].x_true(0));
      rec[i].omega.push_back(m[i].x_true(2));
      rec[i].torque.push_back(m[i].torque_measured);
    }
    const CouplingOutput out = coupling.update(ci[0], ci[1]);
    tau[0] = out.torque_pilot;
    tau[1] = out.torque_copilot;
    if (!std::isfinite(m[0].x_true(0)) || std::abs(m[0].x_true(0)) > 3.0 || std::abs(m[1].x_true(0)) > 3.0) break;
    for (auto& pl : plants) pl.advance();
  }
  return rec;
}

namespace {

// The rig's commanded path of a segment as the plant pilot's intended torque components (see Rig::pilot), at
// `t0` in the session; appended as YAML flow mappings.
void appendTorque(std::ostream& os, const Rig& rig, double t0) {
  auto num = [](double v) {
    std::ostringstream s;
    s.precision(12);
    s << v;
    return s.str();
  };
  for (std::size_t i = 1; i < rig.t.size(); ++i) {
    const double dth = rig.theta[i] - rig.theta[i - 1], dt = rig.t[i] - rig.t[i - 1];
    if (dth == 0.0) continue;
    os << "    - {shape: ramp_hold, t_start: " << num(t0 + rig.t[i - 1]) << ", ramp_time: " << num(dt)
       << ", amplitude: " << num(rig.Kr * dth) << "}\n";
    if (rig.Dr > 0.0)
      os << "    - {shape: step, t_start: " << num(t0 + rig.t[i - 1]) << ", duration: " << num(dt)
         << ", amplitude: " << num(rig.Dr * dth / dt) << "}\n";
  }
  if (std::isfinite(rig.release) && rig.position(rig.release) != 0.0)
    os << "    - {shape: step, t_start: " << num(t0 + rig.release) << ", amplitude: " << num(-rig.Kr * rig.position(rig.release))
       << "}\n";
}

}  // namespace

void writeScenario(const Plan& plan, const std::string& name, const std::string& controller_file,
                   const std::string& path, double true_plant_k, int compensation) {
  std::ofstream os(path);
  if (!os) throw std::runtime_error(path + ": cannot be written");
  os.precision(12);
  os << "# Written by yoke_feel_test --write-scenario: the feel test's rig (a spring " << plan.Kr << " N.m/rad and damper "
     << plan.Dr << " N.m.s/rad\n# to the commanded path) as the pilot model, every test one after the other from "
     << plan.lead << " s (docs/force_feel.md).\n";
  os << "name: " << name << "\n";
  os << "description: \"feel test rig:";
  for (const Segment& s : plan.segments) os << " " << s.test << "@" << plan.lead + s.start;
  os << "\"\n";
  os << "controller: " << controller_file << "\n";
  os << "duration: " << plan.end() << "\n";
  if (true_plant_k > 0.0) os << "true_plant: {k: " << true_plant_k << "}\n";
  if (compensation >= 0) os << "yoke_overrides: {compensate_yoke: " << (compensation == 1 ? "true" : "false") << "}\n";
  os << "pilot:\n";
  const bool first_attached = plan.segments.empty() || plan.segments.front().attached;
  os << "  impedance: {Jp: 0.0, Dp: " << (first_attached ? plan.Dr : 0.0) << ", Kp: " << (first_attached ? plan.Kr : 0.0)
     << "}\n";
  // Impedance events: the rig lets go at a release and takes the yoke again at the next attached segment.
  std::ostringstream ev;
  ev.precision(12);
  bool attached = first_attached;
  for (const Segment& s : plan.segments) {
    const double t0 = plan.lead + s.start;
    if (s.attached != attached)
      ev << "    - {type: clench, t: " << t0 << ", rise_time: 0.0, Jp: 0.0, Dp: " << (s.attached ? plan.Dr : 0.0)
         << ", Kp: " << (s.attached ? plan.Kr : 0.0) << "}\n";
    attached = s.attached;
    if (s.attached && std::isfinite(s.release)) {
      ev << "    - {type: clench, t: " << t0 + s.release << ", rise_time: 0.0, Jp: 0.0, Dp: 0.0, Kp: 0.0}\n";
      attached = false;
    }
  }
  if (!ev.str().empty()) os << "  events:\n" << ev.str();
  std::ostringstream tq;
  tq.precision(12);
  for (const Segment& s : plan.segments)
    if (s.attached) appendTorque(tq, rigOf(plan, s), plan.lead + s.start);
  os << "  torque:" << (tq.str().empty() ? " []\n" : "\n" + tq.str());
}

void writeInputs(const Plan& plan, const std::string& profile, const std::string& path) {
  std::ofstream os(path);
  if (!os) throw std::runtime_error(path + ": cannot be written");
  os.precision(12);
  os << "# Written by yoke_feel_test --write-scenario: the feel test's simulator inputs (scripts/feel_player.py):\n"
        "# on the ground at the plan's q, the trim commands of the trim-rate tests.\n";
  os << "profile: " << profile << "\n";
  os << "period: 0.01\n";
  os << "timeline:\n";
  os << "  - {from: 0.0, to: " << plan.end() + 1.0 << ", flight: {q: " << plan.q << ", on_ground: true}}\n";
  for (const Segment& s : plan.segments)
    if (s.trim != 0)
      os << "  - {from: " << plan.lead + s.start + s.trim_on << ", to: " << plan.lead + s.start + s.trim_off
         << ", trim: {command: " << s.trim << "}}\n";
}

}  // namespace feel_test
}  // namespace active_yoke
