// (36), as docs/theory.md section 4 specifies it: K_P = κ K_P,nom,
//   τ = K_P e - K_D q̇ + J_cᵀf_g + v (f_v - p_s),
//   f_v = v_c·f_g + m g ż_c - q̇_dᵀK_P e - a_c - a_j,
//   S = budget/max_i|v_i|, σ = clamp(f_v, -S, S), p_s = f_v - σ,
//   κ̇ from p_s (Law36Params), U' = ½κ̇ eᵀK_P,nom e - p_s.
// Model-free tracking, feasible.  Claim: V' = -q̇ᵀK_D q̇ - a_c - a_j - p_s + ½κ̇ eᵀK_P,nom e
// <= 0, (37); closure ΔQ + D_j + A_c + A_j - W_rot - Π - U = 0.
// Its state: the stiffness scale κ (LawState::kappa, integrated by the host from κ̇); it
// needs a PSS budget (validate refuses 0).
#include <walker/controller/laws/law_file.hpp>

#include <algorithm>
#include <cmath>

namespace walker::control::laws {
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState& s, Evaluation& out) {
  const Law36Params& k = p.law36;
  const double kappa = std::clamp(s.kappa, k.kappa_min, 1.0);
  jointPd(p.gains, m, kappa, out);
  out.tau_rest += m.JcT_fg;
  out.a_c = law_terms::a_c(p.gains, m);
  out.a_j = law_terms::a_j(p.gains, out);
  out.f_v = law_terms::vcfg_mgzdot(m) - law_terms::qdotdKe(p.gains, m, kappa, out) - out.a_c -
            out.a_j;

  out.pss_active = pssVector(p.pss, m.qdot, out.v);
  double S = pssSigmaBound(p.pss.budget, out.v);  // +inf when v = 0
  for (Eigen::Index i = 0; i < k.torque_limits.size(); ++i)
    if (out.v[i] != 0)
      S = std::min(S, std::max(0.0, k.torque_limits[i] - std::abs(out.tau_rest[i])) /
                          std::abs(out.v[i]));
  const double sigma = std::clamp(out.f_v, -S, S);
  out.p_s = out.f_v - sigma;  // exactly 0 when the clamp does not bind
  out.sigma = out.sigma_applied = sigma;
  out.tau_pss = sigma * out.v;
  out.tau = out.tau_rest + out.tau_pss;
  out.pss_power = m.qdot.dot(out.tau_pss);

  // Variable impedance: κ̇ = 2 p_s/(eᵀK_P,nom e) pays for p_s exactly, within the bounds.
  const double E = out.e.cwiseAbs2().dot(p.gains.K_P);  // eᵀK_P,nom e
  double kappa_dot = 0;
  if (E > 0) {
    const double pay = 2.0 * out.p_s / E;
    if (out.p_s < 0 && kappa > k.kappa_min)
      kappa_dot = std::max(pay, -k.kappa_rate_max);
    else if (out.p_s > 0 && kappa < 1.0)
      kappa_dot = std::min(pay, k.kappa_rise_max);
  }
  out.kappa_dot = kappa_dot;
  // U' = ½ (d/dt of the κ in K_P) eᵀK_P,nom e - p_s.  Inside [κ_min, 1] that κ moves at κ̇.
  // A state that an integrator step carried outside the range is read clamped, so K_P is
  // frozen until the state returns (κ̇ above never pushes it further out): no stiffness
  // change pays anything meanwhile, and U' = -p_s keeps the ledger's closure exact.
  const bool inside = s.kappa >= k.kappa_min && s.kappa <= 1.0;
  out.U_rate = 0.5 * (inside ? kappa_dot : 0.0) * E - out.p_s;
}

// Apart from evaluate: the torque written from the equation, for the replay (κ read
// clamped as the law reads it; σ = clamp(f_v, ±S), S from the budget and the headroom).
ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState& s) {
  const double kappa = std::clamp(s.kappa, p.law36.kappa_min, 1.0);
  replay::JointTerms joint;
  joint.JcT_fg = true;
  const replay::Terms t = replay::terms(p, m, kappa, joint);
  replay::PssUse pss;
  pss.actuator_headroom = true;
  return replay::torque(p, m, t, joint, t.vcfg + t.mgz - t.track - t.a_c - t.a_j, pss);
}

// As (27) with σ = f_v - p_s, f_v = (27)'s σ - a_j, K_P = κK_P,nom (K̇_P = κ̇K_P,nom):
// Q' = -q̇ᵀK_D q̇ - a_c - a_j + P_rot + Π + (½κ̇ eᵀK_P,nom e - p_s)
// =>  ΔQ + D_j + A_c + A_j - W_rot - Π - U = 0; literal (37).
constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "eq36";
  d.info.equation = 36;
  d.info.model_free = true;
  d.info.tracking = true;
  d.info.has_pss = true;
  d.info.kind = "model-free, tracking, feasible";
  d.info.sigma = "f_v - p_s, f_v = v_c . f_g + m g zdot_c - qdot_d^T K_P e - a_c - a_j";
  d.info.terms = "+J_c^T f_g";
  d.info.claim.kind = Claim::Kind::lyapunov;
  d.info.claim.paper_equation = 37;
  d.info.claim.A_j = true;
  d.info.claim.A_c = true;
  d.info.claim.W_rot = true;
  d.info.claim.U = true;
  d.info.claim.storage = "V = KE + 1/2 e^T K_P e, K_P = kappa K_P,nom";
  d.info.claim.literal = "V non-increasing (37)";
  d.info.claim.accounted = "V - W_rot - Pi - U+ non-increasing";
  d.info.inputs.JcT_fg = true;
  d.state.kappa = true;
  d.state.needs_budget = true;
  d.info.inputs.f_g = true;  // v_c . f_g in sigma
  d.evaluate = evaluate;
  d.reference = reference;
  d.outputs[0] = {law36_output::kappa, "1", "the stiffness state kappa, as integrated (K_P = kappa K_P,nom)",
                  [](const Evaluation&, const LawState& st) { return st.kappa; }};
  d.outputs[1] = {law36_output::f_v, "W", "f_v, the power the law asks the PSS for",
                  [](const Evaluation& out, const LawState&) { return out.f_v; }};
  d.outputs[2] = {law36_output::p_s, "W", "p_s = f_v - sigma, withheld by the budget",
                  [](const Evaluation& out, const LawState&) { return out.p_s; }};
  d.output_count = 3;
  d.help = "(27) made feasible: sigma clamped to a budget (and the actuators' headroom), the "
           "withheld dissipation paid by lowering the stiffness kappa: V non-increasing (37).";
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(eq36, kDefinition)

}  // namespace walker::control::laws
