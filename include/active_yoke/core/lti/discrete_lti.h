// Run-time evaluation of a discrete state-space system: no allocation per step.
#pragma once

#include <Eigen/Dense>

#include "active_yoke/core/lti/state_space.h"

namespace active_yoke {

class DiscreteLti {
 public:
  DiscreteLti() = default;
  // Allocates all buffers; throws std::invalid_argument if the system is not discrete or invalid.
  explicit DiscreteLti(const StateSpace& discrete);
  void configure(const StateSpace& discrete);

  // y[k] = C x[k] + D u[k]; then x[k+1] = A x[k] + B u[k]. Returns y[k] (a reference to an internal buffer,
  // valid until the next call). u must have inputs() entries. No allocation.
  const Eigen::VectorXd& step(const Eigen::Ref<const Eigen::VectorXd>& u);
  // Output for the current state and input without advancing the state.
  const Eigen::VectorXd& output(const Eigen::Ref<const Eigen::VectorXd>& u);

  void reset();                                          // x = 0
  void setState(const Eigen::Ref<const Eigen::VectorXd>& x);
  // Seeds the equilibrium for a constant input: x = (I - A)^-1 B u. Returns false (state unchanged) when
  // (I - A) is singular (an integrator in the system). No allocation (the map is computed by configure()).
  bool seedSteadyState(const Eigen::Ref<const Eigen::VectorXd>& u);

  const Eigen::VectorXd& state() const { return x_; }
  const StateSpace& system() const { return sys_; }
  int states() const { return sys_.states(); }
  int inputs() const { return sys_.inputs(); }
  int outputs() const { return sys_.outputs(); }

 private:
  StateSpace sys_;
  Eigen::VectorXd x_, x_next_, y_;
  Eigen::MatrixXd seed_gain_;  // (I - A)^-1 B
  bool has_equilibrium_ = true;
};

}  // namespace active_yoke
