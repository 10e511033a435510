// pd: joint PD with gravity compensation, τ = K_P e - K_D q̇ + G_j.  No PSS, no claim: the
// baseline the paper's laws are compared with (docs/theory.md section 4).
#include <walker/controller/laws/law_file.hpp>

namespace walker::control::laws {
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState&, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j;
  out.v.setZero();
  out.tau_pss.setZero();
  out.tau = out.tau_rest;
}

ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState&) {
  replay::JointTerms joint;
  joint.G = true;
  replay::PssUse pss;
  pss.on = false;
  return replay::torque(p, m, replay::terms(p, m, 1.0, joint), joint, 0.0, pss);
}

// (Q) gives Q' = -q̇ᵀK_D q̇ + q̇ᵀG_j + P_c - m g ż_c = -q̇ᵀK_D q̇ + P_c - u_bᵀG_b by (G):
// the base's gravity power is not a ledger term, so pd claims nothing.
constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "pd";
  d.info.kind = "model-based, regulation (joint PD + gravity)";
  d.info.sigma = "(no PSS)";
  d.info.terms = "+G_j";
  d.info.claim.literal = "(none)";
  d.info.claim.accounted = "(none)";
  d.info.inputs.G = true;
  d.evaluate = evaluate;
  d.reference = reference;
  d.help = "The baseline: joint PD with gravity compensation, no PSS and no claim.";
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(pd, kDefinition)

}  // namespace walker::control::laws
