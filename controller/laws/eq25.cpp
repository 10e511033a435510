// (25): τ = K_P e - K_D q̇ + v (v_c·f_g + m g ż_c).  Model-free regulation.
// Claim: passive, (26): ΔQ <= W_rel - W_rot; closure ΔQ + D_j - W_rel - Π = 0.
#include <walker/controller/laws/law_file.hpp>

namespace walker::control::laws {
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState&, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  applyPss(p.pss, law_terms::vcfg_mgzdot(m), m, out);
}

// Apart from evaluate: the torque written from the equation, for the replay.
ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState&) {
  const replay::JointTerms joint;
  const replay::Terms t = replay::terms(p, m, 1.0, joint);
  return replay::torque(p, m, t, joint, t.vcfg + t.mgz, replay::PssUse{});
}

// t = 0, σ = v_c·f_g + m g ż_c.  Gravity cancels, v_c·f_g = P_rel - P_c (F):
// Q' = -q̇ᵀK_D q̇ + P_rel + Π  =>  ΔQ + D_j - W_rel - Π = 0.
// Literal (26): -q̇ᵀJ_cᵀf_g = P_rel - P_rot (J): ΔQ <= W_rel - W_rot.
constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "eq25";
  d.info.equation = 25;
  d.info.model_free = true;
  d.info.tracking = false;
  d.info.has_pss = true;
  d.info.kind = "model-free, regulation";
  d.info.sigma = "v_c . f_g + m g zdot_c";
  d.info.terms = "(none)";
  d.info.claim.kind = Claim::Kind::passivity;
  d.info.claim.paper_equation = 26;
  d.info.claim.closure_supply = Supply::W_rel;
  d.info.claim.literal_supply = Supply::W_rel;
  d.info.claim.literal_minus_W_rot = true;
  d.info.claim.literal = "dQ <= W_rel - W_rot";
  d.info.claim.accounted = "dQ <= W_rel + Pi";
  d.info.inputs.f_g = true;  // v_c . f_g in sigma
  d.evaluate = evaluate;
  d.reference = reference;
  d.help = "(22) with the GAF power v_c . f_g: passive with respect to the relative work W_rel (26).";
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(eq25, kDefinition)

}  // namespace walker::control::laws
