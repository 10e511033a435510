// (12): τ = K_P e - K_D q̇ + G_j + v (u_bᵀG_b - q̇_dᵀK_P e).  Model-based tracking.
// Claim: passive, (7): ΔQ <= W_c; closure ΔQ + D_j - W_c - Π = 0.
#include <walker/controller/laws/law_file.hpp>

namespace walker::control::laws {
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState&, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j;
  applyPss(p.pss, m.ubG() - law_terms::qdotdKe(p.gains, m, 1.0, out), m, out);
}

// Apart from evaluate: the torque written from the equation, for the replay.
ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState&) {
  replay::JointTerms joint;
  joint.G = true;
  const replay::Terms t = replay::terms(p, m, 1.0, joint);
  return replay::torque(p, m, t, joint, t.ubG - t.track, replay::PssUse{});
}

// t = G_j, σ = u_bᵀG_b - q̇_dᵀK_P e.  (G) cancels gravity, -q̇_dᵀK_P e cancels (S)'s
// q̇_dᵀK_P e:  Q' = -q̇ᵀK_D q̇ + P_c + Π  =>  ΔQ + D_j - W_c - Π = 0; (7).
constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "eq12";
  d.info.equation = 12;
  d.info.model_free = false;
  d.info.tracking = true;
  d.info.has_pss = true;
  d.info.kind = "model-based, tracking";
  d.info.sigma = "u_b^T G_b - qdot_d^T K_P e";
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
  d.help = "(2) for a moving set point: the tracking term cancels the reference's power; passive (7).";
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(eq12, kDefinition)

}  // namespace walker::control::laws
