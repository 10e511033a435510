// What a law's file holds, and the one macro that makes it a row of the law table.
//
// A law is one file, controller/laws/<name>.cpp (or a file of your own, for a law you
// register): in it
//  - its equation: a pure, allocation-free evaluate function, built from jointPd and
//    applyPss (laws.hpp) and the σ terms below;
//  - its declared claim and what it reads: a constexpr LawInfo, checked at compile time
//    (lawInfoIsWellFormed) and at run time against the paper's table by the `claims`
//    check (verification/oracle/paper_claims.hpp);
//  - its state: whether it integrates the κ state (LawState::kappa) and needs a PSS budget;
//  - its help text, for `walker laws`, and its outputs: the quantities of its own it reports
//    as columns of the trajectory CSV (LawOutput, law_table.hpp);
//  - its reference for the torque replay, written from the equation apart from the
//    evaluate function, with the replay kit below (its own PSS vector, its own sums), never
//    with jointPd, applyPss or pss.hpp: the replay compares the two;
// and one WALKER_DEFINE_LAW(name, definition) line that makes it a row.  A built-in law is
// then named once in controller/laws/list.hpp (which gives it its LawId and its place in the
// table, the suites' "paper" selector, `walker laws` and the report); a law of your own is
// installed by registerLaw(lawDefinition_<name>()) (law_table.hpp), the same row.
//
// Pure core: Eigen only.
#pragma once

#include <Eigen/Core>

#include <walker/controller/law_table.hpp>
#include <walker/controller/laws.hpp>

namespace walker::control {

/// One law, as its file defines it: the evaluation (LawEntry::evaluate's contract,
/// law_table.hpp) and the reference (ReferenceFunction's) as plain functions.
struct LawDefinition {
  const char* name = "";              ///< the file's name: a safe name, its LawId's name
  LawInfo info;                       ///< its claim and inputs (info.id: set by the table)
  LawFunction evaluate = nullptr;
  ReferenceLawFunction reference = nullptr;  ///< the replay's reference (nullptr: none)
  LawStateUse state;                  ///< the state it integrates and what that needs
  const char* help = "";              ///< a paragraph for `walker laws`
  /// Its CSV columns of its own (LawOutput, law_table.hpp): the first output_count.
  LawOutput outputs[kMaxLawOutputs] = {};
  int output_count = 0;
};

// --- compile-time checks of a row (WALKER_DEFINE_LAW static_asserts them) ----------------

namespace detail {
constexpr bool sameText(const char* a, const char* b) {
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}
constexpr bool nonEmpty(const char* s) { return s != nullptr && s[0] != '\0'; }
}  // namespace detail

/// The equation list.hpp gives `name` (0 when it is not listed: a law of your own).
constexpr int listedEquation(const char* name) {
#define WALKER_LAW(law, eq) \
  if (detail::sameText(name, #law)) return eq;
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
  return 0;
}

/// A row's LawInfo holds together: a model-free law reads no G, h; only a passivity claim
/// has a literal supply; a law without a PSS claims nothing; a claim of the paper names the
/// inequality it states and carries its texts.
constexpr bool lawInfoIsWellFormed(const LawInfo& i) {
  const Claim& c = i.claim;
  if (i.model_free && (i.inputs.G || i.inputs.h)) return false;
  if (c.kind != Claim::Kind::passivity && (c.literal_supply != Supply::none || c.literal_minus_W_rot))
    return false;
  if (c.kind == Claim::Kind::passivity && c.literal_supply == Supply::none) return false;
  if (!i.has_pss && c.kind != Claim::Kind::none) return false;
  if ((i.equation != 0) != (c.paper_equation != 0)) return false;
  return detail::nonEmpty(i.kind) && detail::nonEmpty(i.sigma) && detail::nonEmpty(i.terms) &&
         detail::nonEmpty(c.storage) && detail::nonEmpty(c.literal) && detail::nonEmpty(c.accounted);
}

/// A row's outputs hold together: a count in [0, kMaxLawOutputs], each named (a name
/// unlike the others'), with a unit, a meaning and a value function.  (That a name is a
/// safe name registerLaw checks, as the table does for the built-in laws.)
constexpr bool lawOutputsAreWellFormed(const LawDefinition& d) {
  if (d.output_count < 0 || d.output_count > kMaxLawOutputs) return false;
  for (int i = 0; i < d.output_count; ++i) {
    const LawOutput& o = d.outputs[i];
    if (!detail::nonEmpty(o.name) || !detail::nonEmpty(o.unit) || !detail::nonEmpty(o.meaning) ||
        o.value == nullptr)
      return false;
    for (int j = 0; j < i; ++j)
      if (detail::sameText(o.name, d.outputs[j].name)) return false;
  }
  return true;
}

// --- the σ terms the laws share (docs/theory.md section 4) --------------------------------
// Every vector expression is coefficient-wise on preallocated vectors: nothing allocates.

namespace law_terms {
inline double a_f(const Gains& g, const Measurement& m) { return m.u_b.cwiseAbs2().dot(g.K_F); }
inline double a_j(const Gains& g, const Evaluation& out) { return out.e.cwiseAbs2().dot(g.K_j); }
inline double a_c(const Gains& g, const Measurement& m) { return m.v_c.cwiseAbs2().dot(g.K_c); }
/// q̇_dᵀK_P e with K_P = κ K_P,nom.
inline double qdotdKe(const Gains& g, const Measurement& m, double kappa, const Evaluation& out) {
  return kappa * m.qdot_des.cwiseProduct(g.K_P).dot(out.e);
}
/// v_c·f_g + m g ż_c, the model-free laws' gravity and GAF power.
inline double vcfg_mgzdot(const Measurement& m) { return m.v_c.dot(m.f_g) + m.mgzdot(); }
}  // namespace law_terms

// --- the replay kit: a reference written from the equation --------------------------------
// Slow on purpose (it allocates, it sums in loops): it runs at output samples, never in the
// control loop, and shares no code with jointPd, applyPss or pss.hpp.

namespace replay {

/// Every scalar term of σ and the joint error, summed from their definitions with
/// K_P = κ K_P,nom.  u_bᵀG_b only with the G term, u_bᵀh_b only with the h term.
struct Terms {
  Eigen::VectorXd e, KP;
  double ubG = 0, ubh = 0, a_f = 0, a_j = 0, a_c = 0, vcfg = 0, track = 0, mgz = 0;
};

/// The joint terms a law adds to K_P e - K_D q̇.
struct JointTerms {
  bool G = false;        ///< + G_j
  bool minus_h = false;  ///< - h_j
  bool JcT_fg = false;   ///< + J_cᵀf_g
};

/// How the PSS term is formed.
struct PssUse {
  bool on = true;                  ///< false: no PSS term (pd)
  bool actuator_headroom = false;  ///< (36): the actuators' headroom bounds σ too
};

Terms terms(const LawParams& p, const Measurement& m, double kappa, const JointTerms& joint);

/// τ = K_P e - K_D q̇ + (joint terms) + v clamp(σ, ±S), v the PSS form's vector from its
/// definition (docs/theory.md section 3), S = budget / max|v_i| (and the headroom); the
/// scale is the magnitude of every term, for the replay's relative tolerance.
ReferenceTorque torque(const LawParams& p, const Measurement& m, const Terms& t,
                       const JointTerms& joint, double sigma, const PssUse& pss);

}  // namespace replay
}  // namespace walker::control

/// Makes the law of this file a row of the table: defines
///   const walker::control::LawDefinition& lawDefinition_NAME();
/// in the enclosing namespace (walker::control::laws for the built-in laws) from DEFINITION,
/// a constexpr LawDefinition of this file, and checks the row at compile time.
#define WALKER_DEFINE_LAW(NAME, DEFINITION)                                                    \
  static_assert(::walker::control::detail::sameText((DEFINITION).name, #NAME),                 \
                "law " #NAME ": its definition's name differs from its file's");              \
  static_assert(::walker::control::lawInfoIsWellFormed((DEFINITION).info),                     \
                "law " #NAME ": its LawInfo does not hold together (lawInfoIsWellFormed)");    \
  static_assert(::walker::control::listedEquation(#NAME) == (DEFINITION).info.equation,        \
                "law " #NAME ": info.equation differs from its line in laws/list.hpp");        \
  static_assert((DEFINITION).evaluate != nullptr, "law " #NAME ": no evaluate function");      \
  static_assert(::walker::control::lawOutputsAreWellFormed(DEFINITION),                        \
                "law " #NAME ": its outputs do not hold together (lawOutputsAreWellFormed)");  \
  static_assert(!(DEFINITION).state.kappa || (DEFINITION).state.needs_budget,                  \
                "law " #NAME ": a law that integrates kappa pays from a budget");              \
  const ::walker::control::LawDefinition& lawDefinition_##NAME() {                             \
    static constexpr ::walker::control::LawDefinition kRow = (DEFINITION);                     \
    return kRow;                                                                               \
  }
