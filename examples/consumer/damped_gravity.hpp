// The damped-gravity law, a law of your own written from the building blocks every
// built-in law uses: law (22) with the joint-error dissipation a_j = eᵀK_j e drawn through
// the PSS,
//   τ = K_P e - K_D q̇ + v σ,   σ = m g ż_c - a_j.
// Its claim, declared here (the paper has none for it), follows from the power balance
// Q' = -q̇ᵀK_D q̇ + σ + Π + P_c - m g ż_c of Q = KE + ½eᵀK_P e (regulation, q̇_d = 0):
//   closure ΔQ + D_j + A_j - W_c - Π = 0, and passivity ΔQ <= W_c (+ Π).
// With its reference for the torque replay, written from that equation apart from the
// law's code.  own_law.cpp registers it in a program; my_law.cpp packs it as a plugin.
#pragma once

#include <walker/controller/law_table.hpp>
#include <walker/controller/pss.hpp>

#include <algorithm>
#include <cmath>

namespace damped_gravity {

namespace control = walker::control;

// The law, from the building blocks every built-in law uses.
inline void evaluate(const control::LawParams& p, const control::Measurement& m,
                     const control::LawState&, control::Evaluation& out) {
  control::jointPd(p.gains, m, 1.0, out);  // e, τ_rest = K_P e - K_D q̇, ½eᵀK_P e, q̇ᵀK_D q̇
  out.a_j = out.e.cwiseAbs2().dot(p.gains.K_j);
  control::applyPss(p.pss, m.mgzdot() - out.a_j, m, out);  // v, σ, τ = τ_rest + v σ
}

// Its reference for the replay, written from the equation, apart from the law's code.
inline control::ReferenceTorque reference(const control::LawParams& p,
                                          const control::Measurement& m,
                                          const control::LawState&) {
  const control::Gains& g = p.gains;
  const int n = m.jointCount();
  double a_j = 0, scale = 0;
  for (int k = 0; k < n; ++k) a_j += g.K_j[k] * (m.q_des[k] - m.q[k]) * (m.q_des[k] - m.q[k]);
  const double sigma = m.mass * m.g * m.v_c[2] - a_j;
  Eigen::VectorXd v(n);
  control::pssVector(p.pss, m.qdot, v);  // the PSS vector of the form the suite asks for
  const double S = control::pssSigmaBound(p.pss.budget, v);
  const double sigma_applied = std::max(-S, std::min(S, sigma));
  control::ReferenceTorque r;
  r.tau.resize(n);
  for (int k = 0; k < n; ++k) {
    const double pd = g.K_P[k] * (m.q_des[k] - m.q[k]), damp = g.K_D[k] * m.qdot[k];
    r.tau[k] = pd - damp + v[k] * sigma_applied;
    scale = std::max(scale, std::abs(pd) + std::abs(damp));
  }
  r.scale = scale + v.cwiseAbs().maxCoeff() * (std::abs(m.mass * m.g * m.v_c[2]) + a_j);
  return r;
}

// Its description: what it reads and the claim it declares.
inline control::LawInfo info() {
  control::LawInfo info;
  info.model_free = true;  // reads q, q̇, m, v_c: no model quantity
  info.tracking = false;
  info.has_pss = true;
  info.kind = "model-free, regulation (your own)";
  info.sigma = "m g zdot_c - a_j";
  info.terms = "(none)";
  info.claim.kind = control::Claim::Kind::passivity;
  info.claim.closure_supply = control::Supply::W_c;
  info.claim.A_j = true;
  info.claim.literal_supply = control::Supply::W_c;
  info.claim.literal = "dQ <= W_c";
  info.claim.accounted = "dQ <= W_c + Pi";
  return info;
}

}  // namespace damped_gravity
