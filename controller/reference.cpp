#include <walker/controller/reference.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include <walker/core/constants.hpp>

namespace walker::control {

Sinusoids::Sinusoids(Eigen::VectorXd q0, Eigen::VectorXd amplitude,
                     Eigen::VectorXd frequency_hz, Eigen::VectorXd phase)
    : q0_(std::move(q0)), a_(std::move(amplitude)), phi_(std::move(phase)) {
  const auto n = q0_.size();
  if (a_.size() != n || frequency_hz.size() != n || phi_.size() != n)
    throw std::invalid_argument("Sinusoids: sizes of q0 (" + std::to_string(n) +
                                "), amplitude (" + std::to_string(a_.size()) +
                                "), frequency (" + std::to_string(frequency_hz.size()) +
                                ") and phase (" + std::to_string(phi_.size()) + ") differ");
  w_ = (2.0 * kPi) * frequency_hz;
}

void Sinusoids::evaluate(double t, Eigen::Ref<Eigen::VectorXd> q_d,
                         Eigen::Ref<Eigen::VectorXd> qdot_d) const {
  for (Eigen::Index i = 0; i < q0_.size(); ++i) {
    const double arg = w_[i] * t + phi_[i];
    q_d[i] = q0_[i] + a_[i] * std::sin(arg);
    qdot_d[i] = a_[i] * w_[i] * std::cos(arg);
  }
}

Blend::Blend(std::shared_ptr<const Reference> a, std::shared_ptr<const Reference> b, double t0,
             double duration)
    : a_(std::move(a)), b_(std::move(b)), t0_(t0), T_(duration) {
  if (!a_ || !b_) throw std::invalid_argument("Blend: a reference is missing");
  if (a_->jointCount() != b_->jointCount())
    throw std::invalid_argument("Blend: the references have " + std::to_string(a_->jointCount()) +
                                " and " + std::to_string(b_->jointCount()) + " joints");
  if (a_->jointCount() > kMaxJoints)
    throw std::invalid_argument("Blend: " + std::to_string(a_->jointCount()) +
                                " joints: at most " + std::to_string(kMaxJoints));
  if (!(duration > 0 && std::isfinite(duration)) || !std::isfinite(t0))
    throw std::invalid_argument("Blend: duration " + std::to_string(duration) +
                                " s: expected a finite duration > 0");
}

void Blend::evaluate(double t, Eigen::Ref<Eigen::VectorXd> q_d,
                     Eigen::Ref<Eigen::VectorXd> qdot_d) const {
  if (t <= t0_) return a_->evaluate(t, q_d, qdot_d);
  if (t >= t0_ + T_) return b_->evaluate(t, q_d, qdot_d);
  // B's values on the stack: a fixed-capacity vector never allocates.
  using Buffer = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
  Buffer qb(q_d.size()), qdb(q_d.size());
  a_->evaluate(t, q_d, qdot_d);
  b_->evaluate(t, qb, qdb);
  const double x = (t - t0_) / T_;
  const double s = x * x * (3 - 2 * x), sdot = 6 * x * (1 - x) / T_;
  for (Eigen::Index i = 0; i < q_d.size(); ++i) {
    const double dq = qb[i] - q_d[i];
    qdot_d[i] = (1 - s) * qdot_d[i] + s * qdb[i] + sdot * dq;
    q_d[i] += s * dq;
  }
}

}  // namespace walker::control
