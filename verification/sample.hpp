// One output sample of a hosted run: plain data (no Simbody), read by the checks.
#pragma once

#include <vector>

#include "controller/ledger.hpp"

namespace walker::sim {

/// One output sample: everything a check or a CSV row needs, at time t.
struct Sample {
  double t = 0;
  std::vector<double> q, qdot, tau;             ///< joints, paper order (tau: applied)
  std::vector<double> q_des, qdot_des;          ///< q_d, q̇_d
  std::vector<double> tau_pss;                  ///< the PSS torque v σ_applied
  std::vector<double> foot_force;               ///< 3 per foot, force on the robot [N]
  double com[3] = {0, 0, 0}, com_vel[3] = {0, 0, 0};
  double trunk_pos[3] = {0, 0, 0}, trunk_rpy[3] = {0, 0, 0};
  double trunk_vel[3] = {0, 0, 0}, trunk_omega[3] = {0, 0, 0};
  double kinetic_energy = 0, potential_gravity = 0, potential_contact = 0;
  double dissipated_contact = 0;
  host::Ledger ledger;
  double kappa = 1;
  double sigma = 0, pss_power = 0, f_v = 0, p_s = 0;
  double spring_energy = 0;  ///< ½eᵀK_P e with the current K_P
  double max_abs_tau_pss = 0;
  bool pss_active = false;
  int feet_in_contact = 0;
  double e_inf = 0;          ///< max_k |q_d,k - q_k| [rad]
  double u_norm = 0;         ///< |u| over all generalized speeds (base and joints)

  // For the animation (every body's pose) and the paper's Figs. 5 and 7 (what the law saw).
  /// 7 per body: origin position [m] and orientation quaternion (w, x, y, z) in Ground;
  /// bodies in bodyNames() order: the base, then the body each joint moves, paper order.
  std::vector<double> body_pose;
  double seen_com_vel[3] = {0, 0, 0};  ///< CoM velocity the law saw at the last sample [m/s]
  std::vector<double> seen_foot_fz;    ///< per foot, the vertical force the law saw [N]

  /// Physics balance E = KE + PE_gravity - W_act - W_c (constant in exact arithmetic).
  double physicsEnergy() const {
    return kinetic_energy + potential_gravity - ledger.W_act - ledger.W_c;
  }
  /// Storage Q = KE + ½eᵀK_P e.
  double storage() const { return kinetic_energy + spring_energy; }
};

}  // namespace walker::sim
