// Desired joint trajectories q_d(t), q̇_d(t) for the control laws.  Pure (no Simbody),
// allocation-free evaluation into caller-sized vectors.
#pragma once

#include <Eigen/Core>
#include <memory>

namespace walker::control {

class Reference {
 public:
  virtual ~Reference() = default;
  virtual int jointCount() const = 0;
  /// q_d(t) and q̇_d(t), each of size jointCount().
  virtual void evaluate(double t, Eigen::Ref<Eigen::VectorXd> q_d,
                        Eigen::Ref<Eigen::VectorXd> qdot_d) const = 0;
};

/// A constant set point (regulation): q_d = q0, q̇_d = 0.
class SetPoint final : public Reference {
 public:
  explicit SetPoint(Eigen::VectorXd q0) : q0_(std::move(q0)) {}
  int jointCount() const override { return static_cast<int>(q0_.size()); }
  void evaluate(double, Eigen::Ref<Eigen::VectorXd> q_d,
                Eigen::Ref<Eigen::VectorXd> qdot_d) const override {
    q_d = q0_;
    qdot_d.setZero();
  }

 private:
  Eigen::VectorXd q0_;
};

/// q_d = q0 + a ∘ sin(2π f t + φ), q̇_d = 2π f ∘ a ∘ cos(2π f t + φ), per joint.
class Sinusoids final : public Reference {
 public:
  Sinusoids(Eigen::VectorXd q0, Eigen::VectorXd amplitude, Eigen::VectorXd frequency_hz,
            Eigen::VectorXd phase);
  int jointCount() const override { return static_cast<int>(q0_.size()); }
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> q_d,
                Eigen::Ref<Eigen::VectorXd> qdot_d) const override;

 private:
  Eigen::VectorXd q0_, a_, w_, phi_;
};

/// From reference A to reference B over [t0, t0 + duration]: q_d = (1 - s) q_A + s q_B
/// with s a C1 smoothstep of time, q̇_d its exact derivative.  A run-time
/// reconfiguration of the walker is such a blend between the gaits (or set points) of
/// two postures of the same robot.  A Blend holds no state but its two references and
/// times: evaluate() keeps B's values on its own stack (at most kMaxJoints joints, the
/// model's limit: verification/simulation/run_reference.cpp asserts the two agree), so that one
/// Blend may be evaluated from any number of threads, and never allocates.
class Blend final : public Reference {
 public:
  /// The most joints a Blend evaluates (the size of its stack buffer).
  static constexpr int kMaxJoints = 256;
  /// Throws std::invalid_argument for a missing reference, references of different joint
  /// counts or more than kMaxJoints, a duration not finite and > 0, or t0 not finite.
  Blend(std::shared_ptr<const Reference> a, std::shared_ptr<const Reference> b, double t0,
        double duration);
  int jointCount() const override { return a_->jointCount(); }
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> q_d,
                Eigen::Ref<Eigen::VectorXd> qdot_d) const override;

 private:
  std::shared_ptr<const Reference> a_, b_;
  double t0_, T_;
};

}  // namespace walker::control
