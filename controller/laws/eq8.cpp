// (8): τ = K_P e - K_D q̇ + G_j - h_j + v (u_bᵀG_b - u_bᵀh_b).  Model-based regulation.
// Claim: V' = -q̇ᵀK_D q̇, (9); closure ΔQ + D_j - Π = 0.
#include <walker/controller/laws/law_file.hpp>

namespace walker::control::laws {
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState&, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j - m.h_j;
  applyPss(p.pss, m.ubG() - m.ubh(), m, out);
}

// Apart from evaluate: the torque written from the equation, for the replay.
ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState&) {
  replay::JointTerms joint;
  joint.G = true;
  joint.minus_h = true;
  const replay::Terms t = replay::terms(p, m, 1.0, joint);
  return replay::torque(p, m, t, joint, t.ubG - t.ubh, replay::PssUse{});
}

// t = G_j - h_j, σ = u_bᵀG_b - u_bᵀh_b.  (G) cancels gravity, (H) cancels P_c:
// Q' = -q̇ᵀK_D q̇ + Π  =>  ΔQ + D_j - Π = 0; literal (9): V' = -q̇ᵀK_D q̇ <= 0.
constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "eq8";
  d.info.equation = 8;
  d.info.model_free = false;
  d.info.tracking = false;
  d.info.has_pss = true;
  d.info.kind = "model-based, regulation";
  d.info.sigma = "u_b^T G_b - u_b^T h_b";
  d.info.terms = "+G_j - h_j";
  d.info.claim.kind = Claim::Kind::lyapunov;
  d.info.claim.paper_equation = 9;
  d.info.claim.literal = "V non-increasing (9)";
  d.info.claim.accounted = "V - Pi non-increasing";
  d.info.inputs.G = true;
  d.info.inputs.h = true;
  d.evaluate = evaluate;
  d.reference = reference;
  d.help = "Theorem 2: gravity and the contact forces compensated; V = Q non-increasing.";
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(eq8, kDefinition)

}  // namespace walker::control::laws
