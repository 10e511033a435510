// The checks of docs/theory.md section 5, evaluated over the output samples of one trial.
// Pure functions of the samples, the law's parameters and the paper's claims
// (verification/oracle/paper_claims.hpp): the law's declaration of its own claim is compared with
// the paper's (check `claims`), never used to judge the law.
//
// Tolerances come from the integrator accuracy and the magnitudes involved, never from
// trial and error.  Every integral of the ledger is a State variable under the
// integrator's relative error control, and Q is computed from the error-controlled
// q and u, so the error of a balance of terms T_1..T_m is of order accuracy × max|T_i|.
// With E_scale = 1 J as the floor:
//   tol(t) = 10 · accuracy · max(E_scale, |T_1(t)|, ..., |T_m(t)|).
// For check 1 the terms are E, KE, PE_gravity, W_act and W_c: E is a difference of terms
// that can each be many times larger than E, when the actuators and the contacts exchange
// joules, and the error of the difference is the sum of the terms' errors.
// Checks of quantities recomputed from the same State (the replay, the PSS identity, the
// law's rates) have rounding tolerances: 1e-9 relative to the magnitudes of their terms,
// a million times the rounding of double arithmetic and far below any wrong formula.
// A run of the fixed-step integrator (rk-merson-fixed, samples with has_step_error) has no
// accuracy to scale by: its energy balances' tolerance is its own step-doubling estimate
// of their integration error, accumulated up to the sample, plus the rounding tolerance
// (physics from the estimate of E, closure and the other balance checks from that of the
// closure residual); see sim::IntegratorKind.  The estimate is not a bound (it can fall
// short where a foot touches down), so those checks are reported and never gate.
// A check's margin is in units of its tolerance: margin = min_t (tol - violation)/tol;
// it passes iff margin >= 0.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/core/enum_names.hpp>
#include <walker/core/mode.hpp>
#include <walker/verification/checks/gas.hpp>
#include <walker/verification/simulation/plausibility.hpp>
#include <walker/verification/simulation/sample.hpp>

namespace walker::control {
struct LawEntry;
}

namespace walker::verify {

struct CheckOptions {
  double accuracy = 1e-6;   ///< the integrator accuracy of the run
  double factor = 10.0;     ///< tolerance = factor · accuracy · scale
  double energy_scale = 1.0;///< E_scale [J]
  double rounding = 1e-9;   ///< relative tolerance of the recomputed quantities
  double e_tol = 0.02;      ///< GAS: joint error bound [rad]
  double u_tol = 0.05;      ///< GAS (regulation): bound on |u|
  /// The law as it ran (gains, PSS form, ε, budget, (36)'s parameters).  Its id must be the
  /// LawInfo's; for a law with a claim its gains must be sized for the samples' joints
  /// (runChecks throws std::invalid_argument otherwise).
  control::LawParams law;
  host::Mode mode = host::Mode::continuous;
  bool torque_limits = false;  ///< actuator limits were on (Π_hold is not zero then)
  /// m g h of the robot standing (h: its CoM height): the scale of the plausibility bound.
  double robot_energy = 1.0;
  double blow_up_factor = 10.0;  ///< a run blew up when an energy term exceeds this × m g h
  /// The literal deficit is also measured from the first sample at or after this time, once
  /// the start has settled [s].
  double settle = 0;
  PlausibilityLimits plausibility;
  /// The gating context of the rows' policies (CheckGating) beside runChecks' literal_gates
  /// and gas_gates: the realistic tier (the claims are margins there), a negative control
  /// (a law made wrong on purpose).
  bool realistic = false;
  bool negative_control = false;
  /// An experiment's expectation (suite.hpp Experiment), judged by check `expectation`.
  struct Expected {
    bool gas = false;    ///< the claim: GAS; else the literal claim
    bool holds = true;   ///< it must hold; else fail
    /// holds, literal: the literal deficit at most this [J] (NaN: the literal check's verdict)
    double deficit_at_most = std::numeric_limits<double>::quiet_NaN();
    std::string experiment, isolates;
  };
  std::optional<Expected> expected;
};

struct CheckResult {
  bool ran = false;         ///< applicable to this law and run
  bool pass = true;
  bool gating = false;
  double margin = std::numeric_limits<double>::infinity();
  double worst = 0;         ///< the violation at the worst sample (the check's unit)
  double tol = 0;           ///< the tolerance there
  double t_worst = 0;       ///< its time [s]
  std::string detail;       ///< what failed, in words (empty when it passed)
  /// Folds one sample's violation v against tolerance tol at time t.
  void add(double violation, double tolerance, double t);
};

/// A check's id: its row in the check table (checkTable()).  The built-in checks are the
/// enumerators, in report order; a check registered with registerCheck has the next id.
enum class CheckId : std::size_t {
  physics, closure, claims, measurement, replay, pss, pi_causes, rates, law36, plausible,
  passivity_literal, passivity_accounted, lyapunov_literal, lyapunov_accounted, gas,
  expectation
};
constexpr std::size_t kBuiltinCheckCount = static_cast<std::size_t>(CheckId::expectation) + 1;
constexpr std::size_t index(CheckId id) { return static_cast<std::size_t>(id); }

struct TrialChecks {
  /// The built-in checks' results (their rows of kChecks name them); a registered check's
  /// result is in `registered` (at(id) finds either).
  CheckResult physics, closure, claims, measurement, replay, pss, pi_causes, rates, law36, plausible;
  CheckResult passivity_literal, passivity_accounted, lyapunov_literal, lyapunov_accounted;
  /// GAS's verdict (pass iff gas.converged; margin ±1; worst |e|∞ at the end against e_tol)
  /// and the analysis behind it.
  CheckResult gas_verdict;
  GasResult gas;
  /// An experiment's expectation (CheckOptions::expected): whether its claim came out as it
  /// must.
  CheckResult expectation;
  std::vector<CheckResult> registered;  ///< by id - kBuiltinCheckCount
  /// How far the literal claim failed [J]: Q_excess(T) = ∫ max(0, Q̇ - s), every instant at
  /// which the storage rose faster than the literal supply s allows (s = 0 for V̇ ≤ 0);
  /// 0 when it held.
  double literal_deficit = 0;
  /// The same from the settling time on (CheckOptions::settle): Q_excess(T) - Q_excess(t_s) [J].
  double literal_deficit_settled = 0;
  /// Plausibility: an energy term exceeded blow_up_factor × m g h.  Not a gate: a finding
  /// about the law, and a reason to keep the run out of the convergence studies' means.
  bool blew_up = false;
  double peak_energy = 0;   ///< max_t of |KE|, |Π|, |W_rot|, |W_act|, |W_c| [J]
  /// Whose claim judged closure and the claim checks: "paper" (a built-in law) or "user"
  /// (a registered law: its declared claim).  A check that did not run for a reason says
  /// why in its detail (ran false): `claims` and `replay` for a registered law.
  std::string claim_source = "paper";
  /// The result of check `id` (a check not run: ran false).
  const CheckResult& at(CheckId id) const;
  CheckResult& at(CheckId id);
  bool gatingPassed() const;
};

/// Makes the checks whose tolerance comes from the integrator's error (the energy
/// balances: physics, closure, Π by cause, (36)'s, the accounted claims: the rows whose
/// gating policy says `estimate_ungates`) report without gating: under fixed steps (the
/// tolerance is an estimate) and in `walker simulate`'s exploratory runs at an accuracy
/// above limits::kMaxAccuracy.  The checks of recomputed quantities (replay, measurement,
/// PSS, rates, claims, plausibility) keep gating.
void ungateEnergyChecks(TrialChecks& c);

/// What a trial's checks are evaluated with: the law, the claim that judges it, the
/// samples, the options, and what the energy balances' tolerances are made of.  A check's
/// function reads it and returns its result (gating is set from its row's policy after).
struct CheckContext {
  const control::LawInfo& law;
  const control::LawEntry& entry;
  /// The claim that judges the law: the paper's for a built-in law, the declared one for a
  /// registered law.
  const control::Claim& claim;
  const std::vector<sim::Sample>& samples;
  const CheckOptions& opt;
  /// Fixed steps with step doubling (rk-merson-fixed): a balance's tolerance is the run's
  /// own estimate of its integration error up to the sample, plus rounding.
  bool doubling = false;
  /// With doubling: the estimates of the physics balance, the closure residual and
  /// Q_excess, summed over the output intervals up to each sample (index as samples).
  std::vector<double> step_error_physics, step_error_closure, step_error_excess;
  bool passivity() const { return claim.kind == control::Claim::Kind::passivity; }
  bool lyapunov() const { return claim.kind == control::Claim::Kind::lyapunov; }
  /// An energy balance's tolerance at sample i for terms of magnitude `scale`: 10 ·
  /// accuracy · max(E_scale, scale), or under doubling the closure residual's estimate up to
  /// i plus rounding.
  double tolerance(double scale, std::size_t i) const;
  /// As tolerance, with `estimate` in place of the closure residual's under doubling.
  double toleranceWith(double estimate, double scale) const;
  /// The ledger's change from the first sample to sample i.
  host::Ledger since(std::size_t i) const;
};

/// A check: its result over the trial, from the context and the results of the checks
/// before it in the table (GAS and the expectation read the claims' results).
using CheckFunction = std::function<CheckResult(const CheckContext&, const TrialChecks&)>;

/// When a check gates (a failure fails the trial).
struct CheckGating {
  enum class Base { always, literal_expected, gas_expected };
  /// always; or only when the suite expects the law's literal claim / GAS to hold.
  Base base = Base::always;
  /// Its tolerance is the integrator's error: where that is an estimate (fixed steps,
  /// walker simulate's exploratory accuracy) it reports without gating.
  bool estimate_ungates = false;
  /// A claim about the law on the ideal robot: in the realistic tier a margin, not a gate.
  bool ideal_claim = false;
  /// It compares the law with its equation or assumes its terms' signs: for a law made
  /// wrong on purpose (a negative control) it reports without gating.
  bool law_as_written = false;
};

/// What a check's tolerance is made of (docs/theory.md section 5).
enum class ToleranceRule {
  integration,  ///< 10 · accuracy · max(E_scale, |terms|), or the step-doubling estimate
  rounding,     ///< 1e-9 relative to the magnitudes of the recomputed terms
  criterion,    ///< its own physical bound (plausibility), a yes/no (claims), GAS's e_tol
};
constexpr EnumNames<ToleranceRule, 3> enumNames(ToleranceRule) {
  return {"tolerance rule",
          {{{ToleranceRule::integration, "integration"},
            {ToleranceRule::rounding, "rounding"},
            {ToleranceRule::criterion, "criterion"}}}};
}

/// A check's column in the terminal summary table: its header and width; checks with the
/// same header share a column (the passivity and Lyapunov forms of one claim), which shows
/// the first of them that ran.  A null header: no column.
struct CheckColumn {
  const char* header = nullptr;
  int width = 8;
};

/// A row of the check table: everything about one check.  Adding a check is one function
/// and one row (here, or registerCheck): runChecks evaluates it, the trial row, merge,
/// the summary, the report, JUnit and the terminal table take it from the table.
struct CheckInfo {
  std::string name;
  /// Where a built-in check's result is kept; null for a registered check.
  CheckResult TrialChecks::*member = nullptr;
  std::string catches;  ///< what kind of error it catches, one line for the report
  CheckGating gating;
  ToleranceRule tolerance = ToleranceRule::rounding;
  CheckColumn column;
  CheckFunction run;
};
/// The built-in checks, in report order (index: CheckId).
extern const std::array<CheckInfo, kBuiltinCheckCount> kChecks;

/// Every check: kChecks, then the registered ones (index: CheckId).
const std::vector<CheckInfo>& checkTable();
const CheckInfo& checkInfo(CheckId id);
/// The check called `name`, if there is one.
std::optional<CheckId> findCheckId(const std::string& name);
/// Adds a check to the table (before any trial runs; not thread-safe against runChecks):
/// runChecks evaluates it after the built-in ones, and everything downstream sees it.
/// Throws std::invalid_argument for an empty or taken name, no function, or a member.
CheckId registerCheck(CheckInfo info);

/// The checks a trial row carries, by id (those that ran).
class RowChecks {
 public:
  /// The result of check `id`, added (not ran) if it was not there.
  CheckResult& operator[](CheckId id);
  const CheckResult* find(CheckId id) const;
  bool empty() const;
  /// The ids present, in table order.
  std::vector<CheckId> ids() const;

 private:
  std::vector<std::optional<CheckResult>> by_id_;
};

/// For a registered law, one sentence for a report: whose claim judged it, that `claims`
/// does not apply, and whether the replay ran; "" for a built-in law.
std::string registeredLawNote(control::LawId id);

/// The closure residual of the law's balance at `s` since `s0` (docs/theory.md section 5):
/// ΔQ + D_j + [A_f] + [A_j] + [A_c] - supply - [W_rot] - Π - [U], with the terms of claim c.
double closureResidual(const control::Claim& c, const sim::Sample& s0, const sim::Sample& s);
/// max |term| of that balance, the scale of its tolerance [J].
double closureScale(const control::Claim& c, const sim::Sample& s0, const sim::Sample& s);

/// Runs every applicable check over a trial's samples (at least two).  `law` is the law's
/// own description.  A built-in law's declared claim is compared with the paper's and
/// everything else is judged by the paper's; a registered law (controller/law_table.hpp) is
/// judged by its declared claim, `claims` does not run (not a law of the paper) and
/// `replay` runs only when it was registered with a reference function.  Every row of the
/// check table runs (kChecks, then the registered ones) and gates by its row's policy
/// (CheckGating): the accounted forms, physics, closure and the independent checks always,
/// the literal forms and GAS when `literal_gates` / `gas_gates` say so; CheckOptions'
/// `realistic` and `negative_control` and fixed steps ungate the rows that say so.
TrialChecks runChecks(const control::LawInfo& law, const std::vector<sim::Sample>& samples,
                      const CheckOptions& opt, bool literal_gates, bool gas_gates);

}  // namespace walker::verify
