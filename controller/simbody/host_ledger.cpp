// The host's ledger: the rate of every term, integrated in the State's z (host_impl.hpp).
#include <walker/controller/simbody/host_impl.hpp>

namespace walker::host {

// Rigid feet: the torque applied from the law's cache `c`, everything else (the law's
// exact evaluation, the contact powers) from `x`.
Powers ControllerHost::Impl::powers(const State& s, const HostCache& c, const HostCache& x) const {
  const control::Evaluation& e = x.eval;
  Powers p = x.contact_powers;
  p.P_act = p.P_stop = 0;
  for (int k = 0; k < n_; ++k) {
    p.P_act += c.m.qdot[k] * appliedTorque(s, c, k);
    p.P_stop += c.m.qdot[k] * stopTorque(c.m, k);
  }
  p.P_pi = p.P_act - (c.m.qdot.dot(e.tau_rest) + e.sigma);
  // Π = σ(q̇ᵀv - 1) + (σ_applied - σ) q̇ᵀv + q̇ᵀ(τ_applied - τ), since τ = τ_rest + v σ_applied.
  const double qv = c.m.qdot.dot(e.v);
  p.P_pi_eps = e.sigma * (qv - 1.0);
  p.P_pi_budget = (e.sigma_applied - e.sigma) * qv;
  p.P_pi_hold = p.P_act - c.m.qdot.dot(e.tau);
  return p;
}

// The ledger's integrands: zdot may be written once Velocity is realized; on rigid feet
// once the reactions exist, at Acceleration.
void ControllerHost::Impl::realizeDynamics(const State& s) const {
  if (!rigid_) writeRates(s, ensureCache(s), ensureCache(s));
}

void ControllerHost::Impl::realizeAcceleration(const State& s) const {
  if (rigid_) writeRates(s, ensureCache(s), ensureExact(s));
}

// `c`: the law's cache (the torque applied); `x`: the exact evaluation (c itself on
// compliant feet).
void ControllerHost::Impl::writeRates(const State& s, const HostCache& c,
                                      const HostCache& x) const {
  const control::Evaluation& e = x.eval;
  const Powers p = powers(s, c, x);
  Ledger rate;
  rate.W_act = p.P_act;
  rate.W_c = p.P_c;
  rate.W_stop = p.P_stop;
  rate.W_body = p.P_body;
  rate.W_rel = p.P_rel;
  rate.W_rot = p.P_rot;
  rate.D_j = e.D_rate;
  rate.Pi = p.P_pi;
  rate.Pi_eps = p.P_pi_eps;
  rate.Pi_budget = p.P_pi_budget;
  rate.Pi_hold = p.P_pi_hold;
  const double touching = c.m.foot_in_contact.sum();
  rate.Pi_flight = touching == 0 ? p.P_pi : 0.0;
  rate.Pi_partial = touching > 0 && touching < nf_ ? p.P_pi : 0.0;
  // Q̇ by the work-energy theorem, KE' = P_act + P_c + P_stop + P_body - m g ż_c, and
  // d/dt ½eᵀκK_P e.
  const control::Measurement& m = c.m;
  const Eigen::VectorXd& K_P = opts_.law.gains.K_P;
  const double e_dot_KP_e = (m.qdot_des - m.qdot).dot(K_P.cwiseProduct(e.e));
  const double Vdot = p.P_act + p.P_c + p.P_stop + p.P_body - m.mass * m.g * m.v_c[2] + e.kappa * e_dot_KP_e +
                      0.5 * e.kappa_dot * e.e.dot(K_P.cwiseProduct(e.e));
  // The literal claim's supply rate (docs/theory.md section 4.2): Q̇ ≤ s.
  const control::Claim& cl = info_.claim;
  double supply = 0;
  if (cl.kind == control::Claim::Kind::passivity) {
    supply = cl.literal_supply == control::Supply::W_c     ? p.P_c
             : cl.literal_supply == control::Supply::W_rel ? p.P_rel
                                                           : 0.0;
    if (cl.literal_minus_W_rot) supply -= p.P_rot;
  }
  rate.Q_excess = std::max(0.0, Vdot - supply);
  rate.A_f = e.a_f;
  rate.A_j = e.a_j;
  rate.A_c = e.a_c;
  rate.U = e.U_rate;
  rate.U_plus = std::max(0.0, e.U_rate);
  // Each cause's part where the host finds that cause absent (zero for a right law).
  const control::PssParams& pss = opts_.law.pss;
  const bool has_pss = info_.has_pss;
  if (has_pss && control::pssActive(pss, c.m.qdot)) rate.Pi_eps_active = p.P_pi_eps;
  const double vmax = e.v.cwiseAbs().maxCoeff();
  const double S = pss.budget > 0 && vmax > 0 ? pss.budget / vmax
                                              : std::numeric_limits<double>::infinity();
  if (has_pss && std::abs(e.sigma) <= S) rate.Pi_budget_unclamped = p.P_pi_budget;
  if (entry_.state.kappa && e.U_rate > 0 && kappaCouldPay(s, x))
    rate.U_plus_unexcused = e.U_rate;
  SimTK::Vector& zdot = s.updZDot(sub_);
  for (std::size_t i = 0; i < kLedgerSize; ++i) zdot[z0_ + int(i)] = rate.*kLedgerTerms[i].member;
  zdot[z0_ + kKappa] = e.kappa_dot;
}

// Law (36): could a falling κ have paid for the withheld dissipation p_s < 0 here?  Yes
// while κ is inside (κ_min, 1], eᵀK_P,nom e > 0 and the paying rate 2 p_s/(eᵀK_P,nom e)
// is within the fall-rate bound.  Decided from the State and the parameters, not from
// the κ̇ the law reports.
bool ControllerHost::Impl::kappaCouldPay(const State& s, const HostCache& c) const {
  const control::Law36Params& k = opts_.law.law36;
  const double kappa = s.getZ(sub_)[z0_ + kKappa];
  if (!(kappa > k.kappa_min && kappa <= 1.0)) return false;
  const double E = (c.m.q_des - c.m.q).cwiseAbs2().dot(opts_.law.gains.K_P);
  if (!(E > 0)) return false;
  return 2.0 * c.eval.p_s / E >= -k.kappa_rate_max;
}

Ledger ControllerHost::Impl::ledger(const State& s) const {
  const SimTK::Vector& z = s.getZ(sub_);
  Ledger l;
  for (std::size_t i = 0; i < kLedgerSize; ++i) l.*kLedgerTerms[i].member = z[z0_ + int(i)];
  return l;
}

Ledger ControllerHost::Impl::ledgerRates(const State& s) const {
  // The integrands are written there.
  sys_.system.realize(s, rigid_ ? Stage::Acceleration : Stage::Dynamics);
  const SimTK::Vector& zdot = s.getZDot(sub_);
  Ledger l;
  for (std::size_t i = 0; i < kLedgerSize; ++i) l.*kLedgerTerms[i].member = zdot[z0_ + int(i)];
  return l;
}

}  // namespace walker::host
