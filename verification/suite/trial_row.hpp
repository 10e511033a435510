// One trial of a verification suite, as a typed record, and its JSON form: one line of
// DIR/trials.jsonl.  This file is the only place that writes or reads that form; the
// runner builds rows, merge and the report read them.
//
// The JSON form: an object per line with the keys of TrialRow below (nested objects for
// initial, checks, gas, robustness, explain, final, ledger).  64-bit seeds are written as decimal
// strings (most JSON readers keep only 53 bits of a number).  NaN and infinities are
// written as null and read back as NaN.  "plan" is the digest of the run's plan
// (verification/suite/plan.hpp) that the row belongs to.  The last key, "checksum", is the
// FNV-1a 64-bit hash (16 hex digits) of the line's text before it, so it covers the row and
// its plan digest; a row whose checksum does not match its content was edited or corrupted
// and is refused.  It is an integrity check, not a signature: anyone can recompute it.  A
// row is also refused when it has a key twice or a key the runner does not write there.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include <walker/controller/pss.hpp>
#include <walker/controller/sensors.hpp>
#include <walker/core/constants.hpp>
#include <walker/core/ledger.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/checks/robustness.hpp>
#include <walker/verification/simulation/run_kinds.hpp>
#include <walker/verification/suite/study.hpp>

namespace walker::verify {


/// Bad input: a malformed row (the message starts "FILE:LINE:"), rows of different runs,
/// a duplicate or missing job (the message names the job and the files).
class RowError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Ledger terms at the end of a trial that explain a literal claim's failure [J].
struct Explain {
  double Pi = kNaN;         ///< Π, power asked for but not delivered, integrated
  double Pi_flight = kNaN;  ///< part of Π accumulated while no foot touched the ground
  double Pi_partial = kNaN; ///< part of Π accumulated while some feet but not all touched
  double Pi_budget = kNaN;  ///< part of Π due to the PSS budget clamp
  double Pi_eps = kNaN;     ///< part of Π due to the ε regularisation or dead band
  double Pi_hold = kNaN;    ///< part of Π due to the zero-order hold and the limits
  double W_rot = kNaN;      ///< base-rotation residual
  double U_plus = kNaN;     ///< (36)'s energy that stiffness modulation could not pay for
  bool flight = false;      ///< airborne at some output sample after touching the ground
  bool fell = false;        ///< trunk below 60 % of its start height, or tilted over 20°
  /// Π not due to flight, partial support or the budget: the ε regularisation / dead band /
  /// sampling while every foot touched the ground.
  double piRest() const { return Pi - Pi_flight - Pi_partial - Pi_budget; }
};

/// The linearized closed loop at the law's equilibrium for the row's configuration
/// (verification/suite/stability_study.hpp): for the stability laws' trials and the map jobs.
struct LinearRecord {
  bool ran = false;
  bool equilibrium = false;   ///< found, with every foot loaded (or a fixed base)
  double growth = kNaN;       ///< the dominant non-neutral Re λ [1/s]
  double frequency_hz = kNaN; ///< its |Im λ| / 2π
  std::string mode;           ///< the coordinate it moves most
  std::string verdict;        ///< "unstable", "stable", "stable up to neutral modes"
};

/// The state at the end of a trial.
struct FinalState {
  double e_inf = kNaN;                     ///< |e|∞ at the end [rad]
  double u_norm = kNaN;                    ///< |u| at the end
  double V0 = kNaN, VT = kNaN;             ///< storage at 0 and at the end [J]
  double V_ratio = kNaN;                   ///< VT/V0
  std::optional<double> convergence_time;  ///< [s]
  double trunk_height = kNaN;              ///< [m]
};

/// The trial's random start (docs/theory.md section 5, families).
struct InitialRecord {
  std::vector<double> q;    ///< joint angles [rad]
  std::vector<double> u;    ///< [ω; v] of the base, then the joint rates
  double base_rpy[3] = {0, 0, 0};
  double lift = 0;          ///< lowest foot above touching [m]
};

/// A suite's falsification search (study "falsify", verification/runner/falsify.hpp): the row is
/// the search's worst trial, and this its outcome beside random sampling's.
struct FalsifyRecord {
  bool ran = false;
  long budget = 0;                       ///< simulations per method
  double search_worst = kNaN, random_worst = kNaN;  ///< the least robustness of each
  long search_worst_at = -1, random_worst_at = -1;  ///< its simulation (0-based; -1: none)
  long search_first_violation = -1, random_first_violation = -1;
  long search_gating_failures = 0, random_gating_failures = 0;
  std::vector<double> q, u;              ///< the worst start as the State (Simbody's order)
};

struct TrialRow {
  // Identity: which job of which run, and its configuration.
  long job = 0, jobs_total = 0;
  std::string suite;
  std::uint64_t master_seed = 0;
  std::string version;            ///< git describe of the code that ran
  std::string plan;               ///< the digest of the run's plan (plan.hpp), 16 hex digits
  Study study = Study::main;
  std::string experiment;         ///< the experiment's name (study "experiment"), else ""
  /// The law's name (control::toString(LawId): a registered law's is the user's).
  std::string law;
  host::Mode mode = host::Mode::continuous;
  control::PssForm pss = control::PssForm::regularized;
  /// A registered law's origin (control::LawEntry::origin: "registered by plugin NAME
  /// VERSION (PATH)"); empty for the built-in laws.  In the row only when not empty.
  std::string law_origin;
  double eps = kNaN;              ///< PSS ε [rad/s]
  std::optional<double> rate_hz;  ///< control rate [Hz]; none in continuous mode
  sim::IntegratorKind integrator = sim::IntegratorKind::cpodes;
  double accuracy = kNaN;
  Tier tier = Tier::ideal;
  control::GafSource gaf = control::GafSource::exact;  ///< the GAF source the law saw
  double torque_scale = 1;        ///< multiplies the actuators' torque limits
  std::string mechanics = "compliant";  ///< model::Mechanics: the robot, or a control's
  std::string start = "touching"; ///< the family's start: touching, standing, equilibrium
  double kp = kNaN, kd = kNaN;    ///< every joint's K_P, K_D when the configuration set them
  /// The gains the job ran with, as verify::gainsText writes them ("K_P 60, K_D 1.5, ...").
  std::string gains;
  double stiffness_scale = 1;     ///< x the contact stiffness of the morphology
  double transition_velocity = kNaN;  ///< the Stribeck transition velocity when set [m/s]
  std::string variant = "none";   ///< an experiment's variant of the law
  std::string family;             ///< "stance", "drop", ...
  long trial = 0;
  std::uint64_t seed = 0;         ///< the trial's seed, SplitMix64(master, k)
  InitialRecord initial;
  /// An experiment's claim ("literal" or "gas") and what it must come out as ("holds",
  /// "fails" or "none"); "none" for the other studies.
  std::string finding = "literal", expect = "none";
  /// An experiment's words (suite.hpp Experiment), carried so that a report of merged rows
  /// needs no suite file: what it isolates, the conclusion if its claim holds or fails.
  std::string isolates, if_holds, if_fails;
  /// The start in the law's equilibrium: its solve's largest residual generalized force
  /// [N or N m] and the feet loaded there (NaN and -1 for the other starts).
  double start_residual = kNaN;
  long start_feet_loaded = -1;

  // Outcome.
  bool ok = false;                ///< the run finished (status "ok")
  std::string error;              ///< why not, when !ok
  /// The trial was interrupted (a signal, JobRun::cancel): not a result.  Not part of the
  /// JSON form: an interrupted trial's row is never written.
  bool interrupted = false;
  double t_end = kNaN;            ///< [s]
  long steps = 0;
  /// Timing: not part of the row's JSON form (rows of equal runs are byte-identical);
  /// the runner writes it to DIR/timing.jsonl, which the report reads when present.
  double wall_seconds = kNaN;
  long integrator_messages = 0;   ///< messages the integrator printed during the trial
  RowChecks checks;               ///< the checks that ran, by id (checks.hpp checkTable())
  GasResult gas;                  ///< the stability analysis (gas.ran for Lyapunov laws)
  LinearRecord linear;            ///< the linearization (linear.ran for Lyapunov laws, maps)
  double literal_deficit = kNaN;  ///< [J], >= 0
  double settle = 0;              ///< the family's settling time [s]
  double literal_deficit_settled = kNaN;  ///< the literal deficit from `settle` on [J]
  bool blew_up = false;           ///< an energy term exceeded 10 m g h
  double peak_energy = kNaN;      ///< the largest energy term [J]
  double robot_energy = kNaN;     ///< m g h of the robot standing: the scale of the deficits [J]
  Explain explain;
  FinalState final;
  host::Ledger ledger;            ///< at the end
  double peak_tau_pss = kNaN;     ///< [N m]
  bool gating_passed = false;
  /// Each claim's robustness (robustness.hpp): the literal and accounted checks' margins,
  /// GAS's from the final state; NaN where the claim does not apply.
  Robustness robustness;
  FalsifyRecord falsify;          ///< study "falsify" only

  // Where a row that was read came from (not part of the JSON form).
  std::string where;  ///< "FILE:LINE"
  std::string text;   ///< the line as read (merge writes it back verbatim)

  /// Check `id`, or nullptr when it did not run.
  const CheckResult* findCheck(CheckId id) const { return checks.find(id); }
  /// The literal claim's check ("passivity_literal" or "lyapunov_literal"), or nullptr.
  const CheckResult* literalCheck() const;
  /// The accounted claim's check ("passivity_accounted" or "lyapunov_accounted"), or nullptr.
  const CheckResult* accountedCheck() const;
};

/// The row's JSON line (no newline), with its checksum.
std::string toJsonLine(const TrialRow& row);

/// The configuration a row shares with the other trials of its group (law, mode, PSS, ε,
/// rate, integrator, accuracy, tier, GAF, torque scale, mechanics, start, kp, kd, gains, contact,
/// variant, experiment, family), as the row writes it and in its order: the report groups
/// and names trials by it.
nlohmann::ordered_json rowConfiguration(const TrialRow& row);

/// Parses one line of trials.jsonl.  `where` ("FILE:LINE") starts every error message,
/// which then names the key and what was expected.  Refuses a row whose checksum does
/// not match, a key given twice in one object, and a key the runner would not write there
/// (the row read back must be the row as written, apart from key order).
TrialRow parseRow(const std::string& line, const std::string& where);

/// FNV-1a, 64 bits, as 16 lowercase hex digits.
std::string checksum(const std::string& text);

/// The largest run file read back (trials.jsonl, timing.jsonl, a partial file): about 80
/// times the rows of the full suite.
constexpr std::uintmax_t kMaxRunFileBytes = std::uintmax_t(1) << 30;

/// Reads DIR/trials.jsonl (blank lines are skipped) and the wall times of DIR/timing.jsonl
/// when it is there, as regular files of at most kMaxRunFileBytes.  Throws RowError naming
/// the file and line of the first malformed row, the file that is no regular file or too
/// large, or the directory if it has no trials.jsonl.
std::vector<TrialRow> readTrials(const std::filesystem::path& dir);
/// Reads every directory's trials.jsonl, in the order given.
std::vector<TrialRow> readTrials(const std::vector<std::filesystem::path>& dirs);

}  // namespace walker::verify
