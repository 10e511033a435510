// (2): τ = K_P e - K_D q̇ + G_j + v (u_bᵀG_b).  Model-based regulation (q̇_d unused).
// Claim: passive, (7): ΔQ <= W_c; closure ΔQ + D_j - W_c - Π = 0.
#include <walker/controller/laws/law_file.hpp>

namespace walker::control::laws {
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState&, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j;
  applyPss(p.pss, m.ubG(), m, out);
}

// Apart from evaluate: the torque written from the equation, for the replay.
ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState&) {
  replay::JointTerms joint;
  joint.G = true;
  const replay::Terms t = replay::terms(p, m, 1.0, joint);
  return replay::torque(p, m, t, joint, t.ubG, replay::PssUse{});
}

// t = G_j, σ = u_bᵀG_b.  q̇ᵀG_j + u_bᵀG_b - m g ż_c = 0 by (G), q̇_d = 0, K̇_P = 0:
// Q' = -q̇ᵀK_D q̇ + P_c + Π  =>  ΔQ + D_j - W_c - Π = 0.
// Literal (7): q̇_fbᵀ[J_cbᵀ; J_cjᵀ]f_p = uᵀh = P_c (H), so ΔQ <= W_c.
constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "eq2";
  d.info.equation = 2;
  d.info.model_free = false;
  d.info.tracking = false;
  d.info.has_pss = true;
  d.info.kind = "model-based, regulation";
  d.info.sigma = "u_b^T G_b";
  d.info.terms = "+G_j";
  d.info.claim.kind = Claim::Kind::passivity;
  d.info.claim.paper_equation = 7;
  d.info.claim.closure_supply = Supply::W_c;
  d.info.claim.literal_supply = Supply::W_c;
  d.info.claim.literal = "dQ <= W_c";
  d.info.claim.accounted = "dQ <= W_c + Pi";
  d.info.inputs.G = true;
  d.evaluate = evaluate;
  d.reference = reference;
  d.help = "Theorem 1: gravity compensated through the PSS; passive with respect to the contact work W_c.";
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(eq2, kDefinition)

}  // namespace walker::control::laws
