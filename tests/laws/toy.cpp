// A tenth law, a toy, written the way the paper's laws are (controller/laws/law_file.hpp):
// one file with its equation, its declared claim, its state, its help text, its output (a
// CSV column of its own) and its replay reference, made a row by WALKER_DEFINE_LAW.  tests/test_toy_law.cpp installs it with
// registerLaw(lawDefinition_toy()) and runs it through the host, the checks and the CLI;
// the WALKER_PLUGIN block at the end lets `walker --plugin` load the same file.
//
// toy: (22) with the joint dissipation a_j drawn through the PSS,
//   τ = K_P e - K_D q̇ + v (m g ż_c - a_j).  Model-free regulation.
// (Q) as for (22), with σ -= a_j:  Q' = -q̇ᵀK_D q̇ - a_j + P_c + Π
//   =>  ΔQ + D_j + A_j - W_c - Π = 0; passive, ΔQ <= W_c - W_rot in the full floating base.
#include <walker/controller/laws/law_file.hpp>
#include <walker/controller/plugin.hpp>

namespace walker::test_laws {
using namespace walker::control;
namespace {

void evaluate(const LawParams& p, const Measurement& m, const LawState&, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.a_j = law_terms::a_j(p.gains, out);
  applyPss(p.pss, m.mgzdot() - out.a_j, m, out);
}

// Apart from evaluate: the torque written from the equation, for the replay.
ReferenceTorque reference(const LawParams& p, const Measurement& m, const LawState&) {
  const replay::JointTerms joint;
  const replay::Terms t = replay::terms(p, m, 1.0, joint);
  return replay::torque(p, m, t, joint, t.mgz - t.a_j, replay::PssUse{});
}

constexpr LawDefinition kDefinition = [] {
  LawDefinition d;
  d.name = "toy";
  d.info.model_free = true;
  d.info.has_pss = true;
  d.info.kind = "model-free, regulation (a toy)";
  d.info.sigma = "m g zdot_c - a_j";
  d.info.terms = "(none)";
  d.info.claim.kind = Claim::Kind::passivity;
  d.info.claim.closure_supply = Supply::W_c;
  d.info.claim.A_j = true;
  d.info.claim.literal_supply = Supply::W_c;
  d.info.claim.literal_minus_W_rot = true;
  d.info.claim.literal = "dQ <= W_c - W_rot";
  d.info.claim.accounted = "dQ + A_j <= W_c + Pi";
  d.evaluate = evaluate;
  d.reference = reference;
  d.help = "A toy: (22) with the joint dissipation a_j drawn through the PSS (tests/laws/toy.cpp).";
  d.outputs[0] = {"toy_a_j", "W", "a_j, the joint dissipation it draws through the PSS",
                  [](const Evaluation& out, const LawState&) { return out.a_j; }};
  d.output_count = 1;
  return d;
}();

}  // namespace

WALKER_DEFINE_LAW(toy, kDefinition)

}  // namespace walker::test_laws

WALKER_PLUGIN("toy", "1.0") {
  host.registerLaw(walker::test_laws::lawDefinition_toy());
}
