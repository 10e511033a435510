// The measurement record (docs/theory.md section 2): sized once, zero-filled.
#include <walker/controller/measurement.hpp>

namespace walker::control {

Measurement::Measurement(int n_joints, int n_feet)
    : q(Eigen::VectorXd::Zero(n_joints)),
      qdot(Eigen::VectorXd::Zero(n_joints)),
      q_des(Eigen::VectorXd::Zero(n_joints)),
      qdot_des(Eigen::VectorXd::Zero(n_joints)),
      G_j(Eigen::VectorXd::Zero(n_joints)),
      h_j(Eigen::VectorXd::Zero(n_joints)),
      JcT_fg(Eigen::VectorXd::Zero(n_joints)),
      foot_p_rel(Eigen::Matrix3Xd::Zero(3, n_feet)),
      foot_v_rel(Eigen::Matrix3Xd::Zero(3, n_feet)),
      foot_force(Eigen::Matrix3Xd::Zero(3, n_feet)),
      foot_in_contact(Eigen::VectorXd::Zero(n_feet)) {}

}  // namespace walker::control
