// (27): τ = K_P e - K_D q̇ + J_cᵀf_g + v (v_c·f_g + m g ż_c - q̇_dᵀK_P e - a_c).
// Model-free tracking.  Claim: V' = -q̇ᵀK_D q̇ - a_c, GAS (30); in the full floating base
// closure ΔQ + D_j + A_c - W_rot - Π = 0.
#include <walker/controller/laws/law_file.hpp>

namespace walker::control::laws {
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState&, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.JcT_fg;
  out.a_c = law_terms::a_c(p.gains, m);
  applyPss(p.pss, law_terms::vcfg_mgzdot(m) - law_terms::qdotdKe(p.gains, m, 1.0, out) - out.a_c,
           m, out);
}

// Apart from evaluate: the torque written from the equation, for the replay.
ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState&) {
  replay::JointTerms joint;
  joint.JcT_fg = true;
  const replay::Terms t = replay::terms(p, m, 1.0, joint);
  return replay::torque(p, m, t, joint, t.vcfg + t.mgz - t.track - t.a_c, replay::PssUse{});
}

// t = J_cᵀf_g, σ = v_c·f_g + m g ż_c - q̇_dᵀK_P e - a_c.  Gravity and q̇_d cancel;
// q̇ᵀJ_cᵀf_g + v_c·f_g + P_c = (P_rot - P_rel) + (P_rel - P_c) + P_c = P_rot (J), (F):
// Q' = -q̇ᵀK_D q̇ - a_c + P_rot + Π  =>  ΔQ + D_j + A_c - W_rot - Π = 0; literal (30).
constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "eq27";
  d.info.equation = 27;
  d.info.model_free = true;
  d.info.tracking = true;
  d.info.has_pss = true;
  d.info.kind = "model-free, tracking";
  d.info.sigma = "v_c . f_g + m g zdot_c - qdot_d^T K_P e - a_c";
  d.info.terms = "+J_c^T f_g";
  d.info.claim.kind = Claim::Kind::lyapunov;
  d.info.claim.paper_equation = 30;
  d.info.claim.A_c = true;
  d.info.claim.W_rot = true;
  d.info.claim.literal = "V non-increasing (30)";
  d.info.claim.accounted = "V - W_rot - Pi non-increasing";
  d.info.inputs.JcT_fg = true;
  d.info.inputs.f_g = true;  // v_c . f_g in sigma
  d.evaluate = evaluate;
  d.reference = reference;
  d.help = "Theorem 6: model-free tracking with the GAF J_c^T f_g and injected a_c: GAS (30).";
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(eq27, kDefinition)

}  // namespace walker::control::laws
