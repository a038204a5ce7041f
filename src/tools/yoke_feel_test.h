// yoke_feel_test: the objective control-feel tests (14 CFR Part 60 App. A 2.a/2.b style) of one feel profile on
// the core simulator (no ROS master). The "test pilot" is a rig: a position-controlled arm (a spring Kr and
// damper Dr to a commanded trajectory, in the plant's pilot model) whose force on the yoke is computed from the
// plant's truth, so the sweep measures the force the bench produces. Each figure is compared with the profile's
// reference: the profile's own numbers where they are closed-form (gradient per segment, trim rate), otherwise the
// ideal feel (Ja theta'' = C_rig - F(theta, omega), RK4 at 0.1 ms, no plant, no servo) under the same rig.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/feel/feel_profile.h"

namespace active_yoke {
namespace feel_test {

struct BenchOptions {
  YokeConfig yoke;
  ControllerConfig controller;
  FeelProfile profile;
  double q = -1.0;                 // dynamic pressure of the tests [Pa]; < 0: the profile's schedule.q_default
  double torque_sensor_gain = 1.0; // the torque the sensor reports / the true one [-] (1.3: a wrong bench)
  int compensation = -1;           // -1: the yoke config's compensate_yoke; 0 off; 1 on
  double rig_stiffness = 8.0;      // Kr [N.m/rad]
  double rig_damping = 1.0;        // Dr [N.m.s/rad]
  double sweep_time = 24.0;        // slow sweep: 0 -> +travel -> -travel -> 0 [s]
  double sweep_periods = 40.0;     // ... and at least this many periods of the yoke on the rig (quasi-static) [-]
  double moderate_sweep_time = 4.0;  // the same path, moderate [s]
  double rapid_sweep_time = 2.0;     // and rapid [s]
  // The plan's timing (the suite's short rostests shorten it; the core report keeps the defaults):
  double settle = 2.0;          // each test's rest before the rig moves (fade-in, the q filter) [s], >= 0
  double release_record = 0.0;  // recorded after a free release [s]; 0: max(8, 5 periods), at most 60
  // The suite's pair joined by the coupling's spring (coupling:=spring, the rig on the pilot's yoke, the copilot's
  // hands off): the plan's rig path reaches the travel against the pair's static force
  // (core/feel/coupled_feel_reference.h) [N.m/rad]; 0: a single yoke.
  double spring_stiffness = 0.0;
};

struct TestItem {
  std::string name;
  double measured = 0.0;
  double reference = 0.0;
  double tolerance = 0.0;  // |measured - reference| <= tolerance passes
  std::string unit;
  bool pass = false;
};

struct Curve {
  std::string name;
  std::vector<double> x, y;
};

struct Report {
  std::string profile;
  double q = 0.0;
  std::vector<TestItem> tests;
  std::vector<Curve> curves;  // sweep_measured / sweep_reference (theta, force), release_<dir>_measured / _reference (t, theta)
  bool pass = false;
  bool diverged = false;
};

Report run(const BenchOptions& options);

// ---- the same tests on a recorded run (the suite on the sim backend, or a live yoke: launch/feel_test.launch) ----

// One test of the plan: the rig's commanded path and release, or the yoke free with a trim command.
struct Segment {
  std::string test;               // static | moderate | rapid | release_positive | release_negative | trim_up | trim_down
  double start = 0.0;             // in the concatenated timeline (after Plan::lead) [s]
  double duration = 0.0;          // [s]
  std::vector<double> t, theta;   // the rig's knots [s from the segment's start], [rad]
  double release = std::numeric_limits<double>::infinity();  // the rig lets go [s from the start]
  bool attached = true;           // false: the yoke free (trim tests)
  int trim = 0;                   // +1 up, -1 down between trim_on and trim_off [s from the start]
  double trim_on = 0.0, trim_off = 0.0;
};

// Every test, one after the other: the suite flies them as one session (the rig is the sim's pilot model).
struct Plan {
  double q = 0.0;                 // [Pa]
  double Kr = 0.0, Dr = 0.0;      // the rig [N.m/rad], [N.m.s/rad]
  double lead = 2.0;              // the session's time before the first test (the controller's fade-in) [s]
  std::vector<Segment> segments;
  double end() const { return segments.empty() ? lead : lead + segments.back().start + segments.back().duration; }
};

// `tests`: the kinds to include (empty: all), e.g. {"static", "release_positive"}.
Plan makePlan(const BenchOptions& options, const std::vector<std::string>& tests = {});

// The session's files for the suite's sim backend (launch/feel_test.launch): `scenario` (the rig as the pilot
// model of config/scenarios, for both yokes or the pilot's only), `inputs` (scripts/feel_player.py's timeline: the
// flight state at the plan's q on the ground, the trim commands). `true_plant_k`/`compensation` make a wrong bench
// on purpose (0 / -1: as configured).
void writeScenario(const Plan& plan, const std::string& name, const std::string& controller_file,
                   const std::string& scenario, double true_plant_k = 0.0, int compensation = -1);
void writeInputs(const Plan& plan, const std::string& profile, const std::string& inputs);

// A recorded yoke: time [s, the session's clock], angle [rad], rate [rad/s], the torque sensor [N.m].
struct Recording {
  std::vector<double> t, theta, omega, torque;
};
Recording readRecordingCsv(const std::string& path);  // columns t,theta,omega,torque (a header line); throws

// The plan flown as one session on the core simulator, as the suite's sim backend flies it: the pilot model (and
// true plant) from `scenario` (a file of writeScenario), the trim commands of the plan, the plant's truth recorded.
Recording flyScenarioOnCore(const BenchOptions& options, const Plan& plan, const std::string& scenario);

enum class ForceSource {
  kRig,     // the rig's spring and damper on the plan's path and the measured angle/rate (the rig is the gauge)
  kSensor,  // the bench's torque sensor (a live yoke moved by a person)
};
// The plan's tests on the recording (resampled at 1 ms; a gap over 5 ms throws), against the same references.
// `force_rec`: the force is taken from that recording (the rig's yoke) and the positions from `rec` (a yoke
// coupled to it): the force the pilot applies against where the other yoke is. `reference_inertia` > 0 replaces
// the profile's Ja in the ideal feel (the coupled pair's, see docs/force_feel.md).
// The pair joined by the coupling's spring (coupling:=spring; both yokes on the same profile, the rig on the
// pilot's, the copilot's hands off), the pilot's yoke analysed: the references are the pair's, the ideal feels
// joined by the spring under the rig (RK4), the gradients the slopes of the derived static force
// (core/feel/coupled_feel_reference.h). (The copilot's yoke does not reach the travel: not analysed.)
struct SpringReference {
  double Kc = 0.0;  // [N.m/rad] > 0
  double Dc = 0.0;  // [N.m.s/rad] >= 0
};
Report analyseRecording(const FeelProfile& profile, const Plan& plan, const Recording& rec, ForceSource force,
                        const Recording* force_rec = nullptr, double reference_inertia = 0.0,
                        const SpringReference* spring = nullptr);

// The plan flown by the pair joined by the coupling's spring on the core simulator: the pilot's yoke as
// flyScenarioOnCore's, the copilot's hands off on the same profile, core/coupling's spring law with the coupling
// node's one-cycle delay. [0] the pilot's recording, [1] the copilot's.
std::array<Recording, 2> flySpringPairOnCore(const BenchOptions& options, const Plan& plan, const std::string& scenario,
                                             double Kc, double Dc);

}  // namespace feel_test
}  // namespace active_yoke
