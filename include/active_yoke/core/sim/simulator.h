// Closed-loop simulation at the loop rate: YokePlantSim + YokeControlLaw, in lockstep.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "active_yoke/core/control/control_law.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"

namespace active_yoke {

struct SimSample {
  double t = 0.0;                // [s]
  std::uint64_t cycle = 0;
  double theta_y = 0.0;          // measured yoke angle [rad]
  double theta_m = 0.0;          // measured motor angle [rad]
  double theta_ref = 0.0;        // admittance output [rad]
  double torque_measured = 0.0;  // C_mes [N.m]
  double torque_command = 0.0;   // C_m computed this sample (after the limit) [N.m]
  double torque_applied = 0.0;   // C_m acting on the plant this period [N.m]
  double motor_current = 0.0;    // from torque_applied [A]
  double pilot_torque = 0.0;     // pilot's intended torque [N.m]
  bool saturated = false;
  double omega_y = 0.0;          // true yoke rate [rad/s] (plant truth, as the mock hardware publishes it)
};

struct SimSummary {
  double peak_abs_theta_y = 0.0;     // [rad]
  double rise_time = -1.0;           // 10 % -> 90 % of the final theta_y [s]; -1 if undefined
  double final_theta_y = 0.0;        // mean over the last 5 % of the run [rad]
  double steady_state_error = 0.0;   // final theta_y - expected (if an expectation was given) [rad]
  double peak_abs_current = 0.0;     // [A]
  bool diverged = false;             // non-finite state, or |theta_y| beyond the divergence bound
};

struct SimulatorConfig {
  PlantSimConfig plant;
  ControlLawConfig control;           // control.sample_time must equal 1 / plant.rate_hz
  double divergence_bound_rad = 3.0;  // |theta_y| beyond this counts as diverged and stops the run [rad]
};

class Simulator {
 public:
  // Throws std::invalid_argument on a bad configuration (naming the field), including a control sample
  // time that differs from 1 / plant.rate_hz. Starts the control law with a first measurement, so the
  // loop is enabled from sample 0 (that measurement draws sensor noise once before the first step()).
  Simulator(const SimulatorConfig& config, const PilotModel& pilot, std::unique_ptr<PositionController> inner,
            const AdmittanceParams& admittance);

  // One cycle: measure, control, command, advance. Returns the sample taken at the start of the cycle.
  // Same as beginCycle() followed by endCycle().
  SimSample step();
  // The two halves of step(), for a supervisor that must act between the sample and the plant update (the
  // safety monitor of MonitoredSimulation): beginCycle() measures, controls and commands; endCycle()
  // integrates the plant over the period. Call them strictly alternately.
  SimSample beginCycle();
  void endCycle();
  // The drive is cut (a safety trip), for good: the control law is stopped and every later command is 0.
  // Called between beginCycle() and endCycle() of sample k, the torque acting over [k, k + 1) (already
  // reported in that sample) is kept and the torque is exactly 0 from period k + max(1, d) on, d being the
  // command delay: with d >= 2 the d - 1 commands already in the drive pipeline still act, because
  // YokePlantSim cannot flush them. With d <= 1 (the bench) that is "zero from the next cycle on".
  void cutDrive();
  bool driveCut() const { return drive_cut_; }
  // Runs for `duration` [s] >= 0, i.e. round(duration * rate) cycles; stops after the first diverged sample
  // (non-finite measurement or command, or |theta_y| > divergence_bound_rad), which is the last one returned.
  std::vector<SimSample> run(double duration);
  // Re-seeds the control law from a fresh measurement (bumpless), e.g. after plant().setState().
  void restartControl();

  // Torque added to the admittance input (sec. 3.2: "a step function is added to the torque measurement").
  void setExternalTorque(const PilotTorqueProfile& profile) { external_ = profile; }

  YokePlantSim& plant() { return plant_; }
  YokeControlLaw& control() { return law_; }
  const SimulatorConfig& config() const { return config_; }
  double divergenceBound() const { return config_.divergence_bound_rad; }  // [rad]

 private:
  SimulatorConfig config_;
  YokePlantSim plant_;
  YokeControlLaw law_;
  PilotTorqueProfile external_;
  bool drive_cut_ = false;
};

// True when a sample shows divergence: a non-finite value or |theta_y| > bound [rad].
bool isDiverged(const SimSample& s, double divergence_bound_rad);

// Summary of a run; `expected_final` [rad], when finite, gives the steady-state error. The rise time runs
// from the first sample's theta_y toward the final value; the 10 % and 90 % crossings are interpolated
// linearly between samples. It is -1 when the response does not move (|final - initial| <= 1e-12 rad) or
// never reaches 90 %.
SimSummary summarize(const std::vector<SimSample>& samples, double expected_final, double divergence_bound_rad);

}  // namespace active_yoke
