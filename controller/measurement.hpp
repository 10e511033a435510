// The measurement record a control law reads (docs/theory.md section 2).
//
// Every law is a pure function of this record, its parameters and its own state.  The
// Simbody host (controller/simbody/host.hpp) fills it exactly from a SimTK::State; a
// sensor model may corrupt it.  The record is sized once at construction; filling and
// reading it never allocates.  No Simbody header is included here.
#pragma once

#include <Eigen/Core>

#include <walker/core/constants.hpp>

namespace walker::control {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct Measurement {
  Measurement() = default;
  /// \param n_joints actuated joints n; \param n_feet feet (potential contacts).
  Measurement(int n_joints, int n_feet);

  int jointCount() const { return static_cast<int>(q.size()); }
  int footCount() const { return static_cast<int>(foot_in_contact.size()); }

  double t = 0;                  ///< time [s]
  Eigen::VectorXd q;             ///< q_j, joint angles (n) [rad]
  Eigen::VectorXd qdot;          ///< q̇_j, joint rates (n) [rad/s]
  Eigen::VectorXd q_des;         ///< q_d, desired angles (n) [rad]
  Eigen::VectorXd qdot_des;      ///< q̇_d, desired rates (n) [rad/s]

  double mass = 0;               ///< m, total mass [kg]
  double g = kGravity;           ///< gravity magnitude [m/s^2]
  Eigen::Vector3d v_c = Eigen::Vector3d::Zero();  ///< CoM velocity in G [m/s]

  Vector6d u_b = Vector6d::Zero();  ///< floating-base speeds [ω; v] in G (Simbody order)
  Vector6d G_b = Vector6d::Zero();  ///< base part of G = g M s_z
  Eigen::VectorXd G_j;              ///< joint part of G (n): the paper's M_jb g S_s [N m]
  Vector6d h_b = Vector6d::Zero();  ///< base part of h = Σ J_iᵀ F_i
  Eigen::VectorXd h_j;              ///< joint part of h (n): the paper's J_cjᵀ f_p [N m]

  Eigen::Vector3d f_g = Eigen::Vector3d::Zero();  ///< Gross Applied Force -Σ F_i [N]
  Eigen::VectorXd JcT_fg;           ///< J_cᵀ f_g = -Σ J_ciᵀ F_i (n) [N m]

  // Per-foot data (columns = feet, in leg order), for the force estimators.
  Eigen::Matrix3Xd foot_p_rel;      ///< p_i - p_c in G [m]
  Eigen::Matrix3Xd foot_v_rel;      ///< v_i - v_c in G [m/s]
  Eigen::Matrix3Xd foot_force;      ///< F_i, force of the ground on foot i, in G [N]
  Eigen::VectorXd foot_in_contact;  ///< 1 where the foot touches the ground, else 0

  /// u_bᵀ G_b [W]
  double ubG() const { return u_b.dot(G_b); }
  /// u_bᵀ h_b [W]
  double ubh() const { return u_b.dot(h_b); }
  /// m g ż_c [W], gravity's power with its sign flipped.
  double mgzdot() const { return mass * g * v_c.z(); }
};

}  // namespace walker::control
