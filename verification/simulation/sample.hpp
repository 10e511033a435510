// One output sample of a hosted run: plain data (no Simbody), read by the checks.
#pragma once

#include <vector>

#include <walker/core/ledger.hpp>

namespace walker::sim {

/// One output sample: everything a check or a CSV row needs, at time t.
struct Sample {
  double t = 0;
  std::vector<double> q, qdot, tau;             ///< joints, paper order (tau: applied)
  std::vector<double> q_des, qdot_des;          ///< q_d, q̇_d
  std::vector<double> tau_pss;                  ///< the PSS torque v σ_applied
  std::vector<double> foot_force;               ///< 3 per foot, force on the robot [N]
  std::vector<double> foot_centre;              ///< 3 per foot, the sphere's centre in Ground [m]
  double com[3] = {0, 0, 0}, com_vel[3] = {0, 0, 0};
  double trunk_pos[3] = {0, 0, 0}, trunk_rpy[3] = {0, 0, 0};
  double trunk_vel[3] = {0, 0, 0}, trunk_omega[3] = {0, 0, 0};
  double weight = 0;         ///< m g, the robot's weight [N]
  double kinetic_energy = 0, potential_gravity = 0, potential_contact = 0;
  double dissipated_contact = 0;
  host::Ledger ledger;
  host::Ledger ledger_rate;  ///< the ledger's integrands here: what the host integrates [W]
  double kappa = 1;          ///< (36)'s stiffness state, as integrated
  double kappa_used = 1;     ///< the κ the law used: the state read clamped to [κ_min, 1]
  double sigma = 0, pss_power = 0, p_s = 0;
  double sigma_applied = 0;  ///< σ after the budget: τ_pss = v σ_applied [W]
  double a_f = 0, a_j = 0, a_c = 0;  ///< the law's injected dissipation rates [W]
  double U_rate = 0;         ///< (36): ½κ̇ eᵀK_P,nom e - p_s [W]
  /// The run's law's outputs (control::LawEntry::outputs), in its order: its CSV columns.
  std::vector<double> law_outputs;
  std::vector<double> tau_law;  ///< the law's torque before the actuator limits (held, sampled)
  // The torque replay (docs/theory.md section 5): the law recomputed here from its
  // equation on a dense measurement (verification/oracle/reference.hpp), at this sample.
  bool replayed = false;       ///< false where the held torque is not this instant's
  double replay_error = 0;     ///< max_k |τ_law,k - τ_ref,k| [N m]
  double replay_applied_error = 0;  ///< max_k |τ_k - limits(τ_ref)_k| [N m]
  double replay_scale = 1;     ///< magnitude of the reference's terms [N m]
  double measure_error = 0;    ///< max |host measurement - dense measurement|
  double measure_scale = 0;    ///< magnitude of the dense measurement's fields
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
  /// Per body, in body_pose's order: the ground's vertical force on it [N] (whole-body
  /// contact; zero on the bodies that carry a foot, which touch through their sphere).
  std::vector<double> body_ground_force;
  double seen_com_vel[3] = {0, 0, 0};  ///< CoM velocity the law saw at the last sample [m/s]
  std::vector<double> seen_foot_fz;    ///< per foot, the vertical force the law saw [N]

  // Fixed-step integration with step doubling (sim::IntegratorKind::rk_merson_fixed):
  // every hold interval is integrated twice from the same start, with steps h and 2h.
  // step_error has one entry per hold interval of the output interval that ends here:
  // (value at the interval's end with steps 2h) - (with steps h), for the energy terms the
  // balances are made of, an estimate of the integration error that interval committed
  // (docs/theory.md section 5.3; the checks sum a balance's changes over the output
  // interval with their signs, as its residual sums the local errors).  has_step_error is false for the error-controlled
  // integrators.
  struct EnergyTerms {
    double kinetic_energy = 0, potential_gravity = 0, spring_energy = 0;
    host::Ledger ledger;
  };
  bool has_step_error = false;
  std::vector<EnergyTerms> step_error;

  /// Physics balance E = KE + PE_gravity - W_act - W_c - W_stop - W_body (constant in
  /// exact arithmetic).
  double physicsEnergy() const {
    return kinetic_energy + potential_gravity - ledger.W_act - ledger.W_c - ledger.W_stop -
           ledger.W_body;
  }
  /// Storage Q = KE + ½eᵀK_P e.
  double storage() const { return kinetic_energy + spring_energy; }
};

/// A sample carrying only the energy terms of s.step_error summed over its output interval
/// (the rest zero): with a zero Sample as the start, any balance of the checks evaluated on
/// it is that balance's estimated error over the interval, with its sign (the balances are
/// linear in these terms, so summing first equals summing the balance per hold interval).
inline Sample stepErrorSample(const Sample& s) {
  Sample x;
  for (const Sample::EnergyTerms& d : s.step_error) {
    x.kinetic_energy += d.kinetic_energy;
    x.potential_gravity += d.potential_gravity;
    x.spring_energy += d.spring_energy;
    for (const host::LedgerTerm& t : host::kLedgerTerms) x.ledger.*t.member += d.ledger.*t.member;
  }
  return x;
}

}  // namespace walker::sim
