#include "controller/reference.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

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
  w_ = (2.0 * M_PI) * frequency_hz;
}

void Sinusoids::evaluate(double t, Eigen::Ref<Eigen::VectorXd> q_d,
                         Eigen::Ref<Eigen::VectorXd> qdot_d) const {
  for (Eigen::Index i = 0; i < q0_.size(); ++i) {
    const double arg = w_[i] * t + phi_[i];
    q_d[i] = q0_[i] + a_[i] * std::sin(arg);
    qdot_d[i] = a_[i] * w_[i] * std::cos(arg);
  }
}

}  // namespace walker::control
