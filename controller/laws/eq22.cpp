// (22): τ = K_P e - K_D q̇ + v (m g ż_c).  Model-free regulation.
// Claim: passive, (24): ΔQ <= W_c - W_rot; closure ΔQ + D_j - W_c - Π = 0.
#include <walker/controller/laws/law_file.hpp>

namespace walker::control::laws {
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState&, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  applyPss(p.pss, m.mgzdot(), m, out);
}

// Apart from evaluate: the torque written from the equation, for the replay.
ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState&) {
  const replay::JointTerms joint;
  const replay::Terms t = replay::terms(p, m, 1.0, joint);
  return replay::torque(p, m, t, joint, t.mgz, replay::PssUse{});
}

// t = 0, σ = m g ż_c cancels gravity directly; q̇_d = 0:
// Q' = -q̇ᵀK_D q̇ + P_c + Π  =>  ΔQ + D_j - W_c - Π = 0.
// Literal (24): -q̇_fdᵀ[I; J_cᵀ]f_g = -v_c·f_g - q̇ᵀJ_cᵀf_g
// = (P_c - P_rel) - (P_rot - P_rel) = P_c - P_rot by (F), (J): ΔQ <= W_c - W_rot.
constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "eq22";
  d.info.equation = 22;
  d.info.model_free = true;
  d.info.tracking = false;
  d.info.has_pss = true;
  d.info.kind = "model-free, regulation";
  d.info.sigma = "m g zdot_c";
  d.info.terms = "(none)";
  d.info.claim.kind = Claim::Kind::passivity;
  d.info.claim.paper_equation = 24;
  d.info.claim.closure_supply = Supply::W_c;
  d.info.claim.literal_supply = Supply::W_c;
  d.info.claim.literal_minus_W_rot = true;
  d.info.claim.literal = "dQ <= W_c - W_rot";
  d.info.claim.accounted = "dQ <= W_c + Pi";
  d.evaluate = evaluate;
  d.reference = reference;
  d.help = "Theorem 5: model-free, the total mass and the CoM velocity only; passive (24).";
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(eq22, kDefinition)

}  // namespace walker::control::laws
