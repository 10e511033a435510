#include <walker/verification/oracle/held_damping.hpp>

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

#include <walker/model/simbody/walker_model.hpp>

namespace walker::verify {

double heldDampingRadius(const model::Morphology& m, const Eigen::VectorXd& K_D, double period,
                         bool feet_pinned) {
  if (!(period > 0))
    throw std::invalid_argument("heldDampingRadius: the control period must be > 0 s, not " +
                                std::to_string(period));
  model::WalkerModel w(m);
  const int n = w.jointCount();
  if (K_D.size() != n || !(K_D.array() > 0).all())
    throw std::invalid_argument("heldDampingRadius: K_D needs " + std::to_string(n) +
                                " positive entries");
  w.finalize();
  SimTK::State s = w.standingState();
  w.system().realize(s, SimTK::Stage::Position);
  Eigen::MatrixXd A(n, n);
  if (!feet_pinned) {
    // A = S M⁻¹ Sᵀ, column by column: M⁻¹ times a unit generalized force on joint k.
    SimTK::Vector f(s.getNU(), 0.0), udot;
    for (int k = 0; k < n; ++k) {
      f = 0;
      f[w.joints()[k].u] = 1;
      w.matter().multiplyByMInv(s, f, udot);
      for (int i = 0; i < n; ++i) A(i, k) = udot[w.joints()[i].u];
    }
  } else {
    // Each foot's lowest point held (a stiff contact over the period): the mobility
    // M⁻¹ - M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁺ J M⁻¹, J the points' station Jacobians.
    const int nu = s.getNU();
    SimTK::Matrix Ms;
    w.matter().calcM(s, Ms);
    Eigen::MatrixXd M(nu, nu);
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nu; ++j) M(i, j) = Ms(i, j);
    SimTK::Array_<SimTK::MobilizedBodyIndex> bodies;
    SimTK::Array_<SimTK::Vec3> points;
    for (const host::Foot& f : w.feet()) {
      bodies.push_back(f.body);
      points.push_back(f.centre_B - f.radius * (~w.matter().getMobilizedBody(f.body)
                                                    .getBodyRotation(s) * SimTK::Vec3(0, 0, 1)));
    }
    SimTK::Matrix Js;
    w.matter().calcStationJacobian(s, bodies, points, Js);
    Eigen::MatrixXd J(Js.nrow(), nu);
    for (int i = 0; i < Js.nrow(); ++i)
      for (int j = 0; j < nu; ++j) J(i, j) = Js(i, j);
    const Eigen::MatrixXd Minv = M.ldlt().solve(Eigen::MatrixXd::Identity(nu, nu));
    const Eigen::MatrixXd JMJ = J * Minv * J.transpose();
    const Eigen::MatrixXd P =
        Minv - Minv * J.transpose() *
                   JMJ.completeOrthogonalDecomposition().pseudoInverse() * J * Minv;
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) A(i, k) = P(int(w.joints()[i].u), int(w.joints()[k].u));
  }
  // K_D^½ A K_D^½ is symmetric with the eigenvalues of A K_D.
  const Eigen::VectorXd r = K_D.cwiseSqrt();
  const Eigen::MatrixXd B = r.asDiagonal() * (0.5 * (A + A.transpose())) * r.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B, Eigen::EigenvaluesOnly);
  return period * eig.eigenvalues().maxCoeff();
}

}  // namespace walker::verify
