// The law table: the built-in laws (pd and the paper's nine, one file each in
// controller/laws/, named once in controller/laws/list.hpp) and the laws a program
// registers at run time, each with its description (LawInfo: the claim it
// declares, the measurement fields it reads) and its evaluation.  A registered law gets a
// LawId of its own, past the built-in ones, that every part of the project takes where it
// takes a built-in id: the host (HostOptions::law.id), the suites' "laws" (by name, through
// parseLawId), the runner, the trial rows and the report.
//
// What the verification makes of a registered law (verification/checks/checks.hpp):
//  - its closure and its literal claim are judged with the claim it declares, since the
//    paper has none for it; the report says "declared by the user, not the paper's";
//  - the `claims` check, which compares a declaration with the paper's table, does not
//    run ("not applicable: not a law of the paper");
//  - the torque replay runs against the reference function given at registration; a law
//    registered without one is not replayed, and the check says so;
//  - every other check (physics, measurement, PSS, Π by cause, rates, GAS) runs as for
//    the paper's laws.
//
// Pure core: Eigen only.  Registration is thread-safe; register before running.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/core/safe_name.hpp>

namespace walker::control {

/// A law's evaluation.  Before it is called, `out` is sized for the measurement's n joints
/// and every field is zero (κ = 1).  It must fill, as the built-in laws do (the helpers
/// jointPd and applyPss of laws.hpp fill most of them):
///  - e = q_d - q, tau_rest (the law without its PSS term), v, tau_pss = v σ_applied,
///    tau = tau_rest + tau_pss, sigma (the power the law asks the PSS for), sigma_applied
///    (after a budget), pss_power = q̇ᵀtau_pss, pss_active;
///  - spring_energy = ½ eᵀK_P e (the storage Q = KE + spring_energy of the closure) and
///    D_rate = q̇ᵀK_D q̇ (the ledger's D_j);
///  - a_f, a_j, a_c where its claim counts them (the `rates` check recomputes them from
///    the gains), and U_rate, kappa_dot where it uses the κ state (LawState::kappa, which the
///    host integrates from kappa_dot).
/// It must not allocate in the control loop and must not resize `out`.
using EvaluateFunction =
    std::function<void(const LawParams&, const Measurement&, const LawState&, Evaluation&)>;
/// The same as a plain function: a law file's evaluation (controller/laws/law_file.hpp).
using LawFunction = void (*)(const LawParams&, const Measurement&, const LawState&, Evaluation&);

/// The replay's reference for a registered law: its torque τ (before any actuator limit)
/// written from its equation, independently of the evaluate function, on the measurement
/// the verification computes the dense way (every field filled).  `scale` is the
/// magnitude of its terms summed [N m]: the replay's tolerance is 1e-9 × max(1, scale).
struct ReferenceTorque {
  Eigen::VectorXd tau;
  double scale = 1;
};
using ReferenceFunction =
    std::function<ReferenceTorque(const LawParams&, const Measurement&, const LawState&)>;
/// The same as a plain function: a law file's reference.
using ReferenceLawFunction = ReferenceTorque (*)(const LawParams&, const Measurement&,
                                                 const LawState&);

/// A quantity of its own that a law reports at every output sample, beside the ones every
/// law has (σ, the PSS power, the spring energy): one column of the trajectory CSV, named
/// `name`, in the order the law lists them (README.md, "CSV columns").  (36)'s are its
/// stiffness state κ, f_v and p_s.
struct LawOutput {
  const char* name = "";     ///< a safe name, the column's; unlike every other column's
  const char* unit = "";     ///< "1", "W", "J", ...
  const char* meaning = "";  ///< a line for `walker laws`
  /// Its value from the sample's evaluation and the law's state there (κ as integrated).
  double (*value)(const Evaluation& out, const LawState& state) = nullptr;
};
/// The most outputs one law declares.
constexpr int kMaxLawOutputs = 8;

struct LawDefinition;  // a law's file, as one row (controller/laws/law_file.hpp)

/// One row of the table.
struct LawEntry {
  std::string name;             ///< toString(id)
  LawInfo info;                 ///< info.id is the law's id; its text points into this entry
  EvaluateFunction evaluate;    ///< the evaluation (built-in laws: control::evaluate)
  /// A built-in law's evaluation, called directly by control::evaluate (nullptr for a
  /// registered law, which runs through `evaluate` and its checks).
  LawFunction function = nullptr;
  /// The torque replay's reference (empty: none given, and the law is not replayed).  A
  /// built-in law's is the one its file writes from the equation, apart from its evaluation
  /// (controller/laws/law_file.hpp, the replay kit).
  ReferenceFunction reference;
  LawStateUse state;            ///< the state it integrates (κ) and whether it needs a budget
  std::string help;             ///< a paragraph for `walker laws` (may be empty)
  std::vector<LawOutput> outputs;  ///< its CSV columns of its own (a law file's; else none)
  bool builtin = false;         ///< pd or a law of the paper
  /// Where a registered law comes from: "registered by the program", or "registered by
  /// plugin NAME VERSION (PATH)" for a plugin's (controller/plugin.hpp).  Empty for the
  /// built-in laws.  Trial rows carry it.
  std::string origin;
  // The text of a registered law's LawInfo, owned here.
  std::string kind, sigma, terms, storage, literal, accounted;
};

/// Registers a law of your own under `name` and returns its id.  `info.id` is ignored (the
/// table assigns it); `info.equation` and `info.claim.paper_equation` must be 0 (it is not a
/// law of the paper).  Throws std::invalid_argument, naming the field and the value, for a
/// name that is not a safe name (1 to 64 characters of A-Z a-z 0-9 _ . -, starting with a
/// letter or digit) or is taken, an empty evaluate function, a model-free law that reads G
/// or h, or a claim that declares a paper equation.
/// `origin` (LawEntry::origin) defaults to "registered by the program".
LawId registerLaw(const std::string& name, const LawInfo& info, EvaluateFunction evaluate,
                  ReferenceFunction reference = {}, std::string origin = {});

/// Registers the law a law file defines (law_file.hpp, WALKER_DEFINE_LAW) under its name:
/// the row the built-in laws' files define, installed the way the table installs
/// theirs, with the contract and the errors of the registerLaw above; its state, help
/// text and outputs join its entry.  Also refused: an output count outside
/// [0, kMaxLawOutputs], an output whose name is not a safe name or is another output's,
/// whose unit or meaning is empty or whose value function is null.
LawId registerLaw(const LawDefinition& definition, std::string origin = {});

/// A safe name (a law's, a plugin's): the one rule of core/safe_name.hpp.
using walker::isSafeName;

/// The entry of a built-in or registered id; throws std::invalid_argument for another.
const LawEntry& lawEntry(LawId id);
/// The same, or nullptr for an id that is neither.
const LawEntry* findLawEntry(LawId id);
/// pd or one of the paper's nine (allLaws()).
bool isBuiltinLaw(LawId id);
/// The registered laws, in registration order.
std::vector<LawId> registeredLaws();
/// Every law's name: allLaws() in order, then the registered ones.
std::vector<std::string> lawNames();
/// Every law's id, in the same order.
std::vector<LawId> lawIds();

}  // namespace walker::control
