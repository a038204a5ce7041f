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
  const int n = sys_.states();
  if (n == 0) return true;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(n, n) - sys_.A);
  if (!lu.isInvertible()) return false;
  x_ = lu.solve(sys_.B * u);
  return true;
}

}  // namespace active_yoke
