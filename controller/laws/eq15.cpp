// (15): τ = K_P e - K_D q̇ + G_j - h_j + v (u_bᵀG_b - u_bᵀh_b - q̇_dᵀK_P e - a_f - a_j).
// Model-based tracking.  Claim: V' = -q̇ᵀK_D q̇ - a_f - a_j, GAS (11); closure
// ΔQ + D_j + A_f + A_j - Π = 0.
#include <walker/controller/laws/law_file.hpp>

namespace walker::control::laws {
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState&, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j - m.h_j;
  out.a_f = law_terms::a_f(p.gains, m);
  out.a_j = law_terms::a_j(p.gains, out);
  applyPss(p.pss,
           m.ubG() - m.ubh() - law_terms::qdotdKe(p.gains, m, 1.0, out) - out.a_f - out.a_j, m,
           out);
}

// Apart from evaluate: the torque written from the equation, for the replay.
ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState&) {
  replay::JointTerms joint;
  joint.G = true;
  joint.minus_h = true;
  const replay::Terms t = replay::terms(p, m, 1.0, joint);
  return replay::torque(p, m, t, joint, t.ubG - t.ubh - t.track - t.a_f - t.a_j, replay::PssUse{});
}

// t = G_j - h_j, σ = u_bᵀG_b - u_bᵀh_b - q̇_dᵀK_P e - a_f - a_j.  (G), (H) and the q̇_d
// term cancel:  Q' = -q̇ᵀK_D q̇ - a_f - a_j + Π  =>  ΔQ + D_j + A_f + A_j - Π = 0; (11).
constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "eq15";
  d.info.equation = 15;
  d.info.model_free = false;
  d.info.tracking = true;
  d.info.has_pss = true;
  d.info.kind = "model-based, tracking";
  d.info.sigma = "u_b^T G_b - u_b^T h_b - qdot_d^T K_P e - a_f - a_j";
  d.info.terms = "+G_j - h_j";
  d.info.claim.kind = Claim::Kind::lyapunov;
  d.info.claim.paper_equation = 11;
  d.info.claim.A_f = true;
  d.info.claim.A_j = true;
  d.info.claim.literal = "V non-increasing (11)";
  d.info.claim.accounted = "V - Pi non-increasing";
  d.info.inputs.G = true;
  d.info.inputs.h = true;
  d.evaluate = evaluate;
  d.reference = reference;
  d.help = "(10) for a moving set point: GAS tracking (11).";
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(eq15, kDefinition)

}  // namespace walker::control::laws
