#include "active_yoke/core/lti/discrete_lti.h"

#include <stdexcept>

namespace active_yoke {

DiscreteLti::DiscreteLti(const StateSpace& discrete) { configure(discrete); }

void DiscreteLti::configure(const StateSpace& discrete) {
  discrete.validate("DiscreteLti");
  if (!discrete.isDiscrete()) throw std::invalid_argument("DiscreteLti: the system must be discrete (sample_time > 0)");
  sys_ = discrete;
  x_ = Eigen::VectorXd::Zero(sys_.states());
  x_next_ = Eigen::VectorXd::Zero(sys_.states());
  y_ = Eigen::VectorXd::Zero(sys_.outputs());
  // The equilibrium map x = (I - A)^-1 B u, once, so that seeding on the control thread does not allocate.
  const int n = sys_.states();
  has_equilibrium_ = true;
  seed_gain_ = Eigen::MatrixXd::Zero(n, sys_.inputs());
  if (n > 0) {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(n, n) - sys_.A);
    has_equilibrium_ = lu.isInvertible();
    if (has_equilibrium_) seed_gain_ = lu.solve(sys_.B);
  }
}

const Eigen::VectorXd& DiscreteLti::output(const Eigen::Ref<const Eigen::VectorXd>& u) {
  y_.noalias() = sys_.C * x_;
  y_.noalias() += sys_.D * u;
  return y_;
}

const Eigen::VectorXd& DiscreteLti::step(const Eigen::Ref<const Eigen::VectorXd>& u) {
  output(u);
  x_next_.noalias() = sys_.A * x_;
  x_next_.noalias() += sys_.B * u;
  x_.swap(x_next_);
  return y_;
}

void DiscreteLti::reset() { x_.setZero(); }

void DiscreteLti::setState(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != x_.size()) throw std::invalid_argument("DiscreteLti::setState: wrong state dimension");
  x_ = x;
}

bool DiscreteLti::seedSteadyState(const Eigen::Ref<const Eigen::VectorXd>& u) {
  if (!has_equilibrium_) return false;
  if (sys_.states() > 0) x_.noalias() = seed_gain_ * u;
  return true;
}

}  // namespace active_yoke
