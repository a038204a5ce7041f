// yoke_feel_test: the objective control-feel tests (14 CFR Part 60 App. A 2.a/2.b style) of one feel profile on
// the core simulator (no ROS master). The "test pilot" is a rig: a position-controlled arm (a spring Kr and
// damper Dr to a commanded trajectory, in the plant's pilot model) whose force on the yoke is computed from the
// plant's truth, so the sweep measures the force the bench produces. Each figure is compared with the profile's
// reference: the profile's own numbers where they are closed-form (gradient per segment, trim rate), otherwise the
// ideal feel (Ja theta'' = C_rig - F(theta, omega), RK4 at 0.1 ms, no plant, no servo) under the same rig.
#pragma once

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
  double moderate_sweep_time = 4.0;  // the same path, moderate [s]
  double rapid_sweep_time = 2.0;     // and rapid [s]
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

}  // namespace feel_test
}  // namespace active_yoke
