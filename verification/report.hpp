// The far end of the verification pipeline (SPEC.md section 5): reading the rows the
// trial runner writes to DIR/trials.jsonl (one JSON object per trial), merging shards,
// summarising (OUT/summary.json) and reporting (OUT/report.md, OUT/plots/).
//
// Pure: no Simbody, no simulation.  It reads rows and writes files; the only process it
// starts is gnuplot, for the plots, and a missing or failing gnuplot is reported, never
// fatal.
//
// Decisions (also stated in report.md where they matter):
// - An error row (status "error") means the trial's checks could not be run.  It is listed
//   with its seed and reason.  In the main trials it counts as a gating failure and makes
//   gating_passed false; in a convergence study (a run that exploded or hit its budget at
//   some ε or rate) it is a finding, counted in summary "study_errors" and shown in the
//   study's table.
// - Merging refuses rows of different runs: another suite, master seed or jobs_total.  A
//   version mismatch (shards built from different code) is refused too unless
//   MergeOptions::allow_version_mismatch; then it is a warning, summary.json says
//   "version": "mixed" and lists every version, and report.md says so at the top.
// - Merging refuses a job index that appears twice (naming the job and both files) and
//   jobs missing from 0..jobs_total-1 (listing the first few).  Summarising one directory
//   refuses duplicates but not gaps (a shard may be summarised on its own); summary.json
//   then says "complete": false and report.md says PARTIAL.
// - summary.json depends only on the set of rows, not on their order, the directories or
//   timing: it carries no wall-clock field, so two runs with equal results give equal
//   summaries.  Timing goes to report.md only.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace walker::report {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

/// Bad input: a malformed row (the message starts "FILE:LINE:"), rows of different runs,
/// a duplicate or missing job (the message names the job and the files).
class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One check of one trial: row["checks"][name].  JSON null reads as NaN.
struct CheckResult {
  bool pass = false;
  double margin = kNaN;           ///< (tol - violation)/tol, in units of tol; pass iff margin >= 0
  double worst = kNaN;            ///< the violation at its worst (the check's unit, J for energies)
  double tol = kNaN;              ///< tolerance (same unit)
  double t_worst = kNaN;          ///< time of the worst violation [s]
  bool gating = false;            ///< this check gates CI for this trial
  std::optional<bool> converged;  ///< "gas" only
  std::optional<double> time;     ///< "gas" only: convergence time [s], none if not converged
};

/// Ledger terms at the end of a trial that explain a literal claim's failure [J].
struct Explain {
  double Pi = kNaN;         ///< Π, power asked for but not delivered, integrated
  double Pi_flight = kNaN;  ///< part of Π accumulated while no foot touched the ground
  double Pi_budget = kNaN;  ///< part of Π due to the PSS budget clamp
  double W_rot = kNaN;      ///< base-rotation residual
  double U_plus = kNaN;     ///< (36)'s energy that stiffness modulation could not pay for
  bool flight = false;      ///< airborne at some output sample
  /// Optional split of Π by cause (when the row has it): ε / dead band, zero-order hold.
  std::optional<double> Pi_eps, Pi_hold;
  /// Π not due to flight or the budget: the ε regularisation / dead band / sampling.
  double piRest() const { return Pi - Pi_flight - Pi_budget; }
};

/// row["final"].
struct FinalState {
  double e_inf = kNaN;                     ///< |e|∞ at the end [rad]
  double u_norm = kNaN;                    ///< |u| at the end
  double V0 = kNaN, VT = kNaN;             ///< storage at 0 and at the end [J]
  double V_ratio = kNaN;                   ///< VT/V0 (NaN when the row has null)
  std::optional<double> convergence_time;  ///< [s]
};

/// One row of trials.jsonl, parsed.  Keys beyond the schema are kept in `raw` only.
struct TrialRow {
  long job = 0, jobs_total = 0;  ///< global job index in 0..jobs_total-1, and the count
  std::string suite;
  std::uint64_t master_seed = 0;
  std::string version;            ///< git describe of the code that ran
  std::string study;              ///< "main", "eps" or "rate"
  std::string law, mode, pss;     ///< e.g. "eq22", "continuous"|"sampled", "regularized"
  double eps = kNaN;              ///< PSS ε [rad/s]
  std::optional<double> rate_hz;  ///< control rate [Hz]; none in continuous mode
  std::string integrator;
  double accuracy = kNaN;
  std::string family;  ///< "stance" or "drop"
  long trial = 0;
  std::uint64_t seed = 0;  ///< the trial's seed, SplitMix64(master, k)
  bool ok = false;         ///< status == "ok"
  std::string error;       ///< reason, when !ok
  double t_end = kNaN;     ///< [s]
  long steps = 0;
  double wall_seconds = kNaN;  ///< timing only: never in summary.json
  std::map<std::string, CheckResult> checks;
  double literal_deficit = kNaN;  ///< [J], >= 0
  Explain explain;
  FinalState final;
  double peak_tau_pss = kNaN;  ///< [N m]

  Json raw;           ///< the object as read
  std::string text;   ///< the line as read (merge writes it back verbatim)
  std::string where;  ///< "FILE:LINE"

  /// The check called `name`, or nullptr.
  const CheckResult* findCheck(const std::string& name) const;
  /// The literal claim's check ("passivity_literal" or "lyapunov_literal"), or nullptr.
  const CheckResult* literalCheck() const;
  /// The accounted claim's check ("passivity_accounted" or "lyapunov_accounted"), or nullptr.
  const CheckResult* accountedCheck() const;
};

// ---------------------------------------------------------------------------------------
// Reading

/// Parses one line of trials.jsonl.  `where` ("FILE:LINE") starts every error message,
/// which then names the key and what was expected.
TrialRow parseRow(const std::string& line, const std::string& where);

/// Reads DIR/trials.jsonl (blank lines are skipped).  Throws ReportError naming the file
/// and line of the first malformed row, or the directory if it has no trials.jsonl.
std::vector<TrialRow> readTrials(const fs::path& dir);

/// Reads every directory's trials.jsonl, in the order given.
std::vector<TrialRow> readTrials(const std::vector<fs::path>& dirs);

// ---------------------------------------------------------------------------------------
// Merging

struct MergeOptions {
  /// Merge shards built from different code (a warning instead of an error).
  bool allow_version_mismatch = false;
};

/// Checks that all rows come from one run: same suite, master seed and jobs_total, and
/// (unless allowed) the same version.  Returns warnings; throws ReportError naming both
/// values and the rows they came from.
std::vector<std::string> checkSameRun(const std::vector<TrialRow>& rows,
                                      const MergeOptions& options);

/// Throws ReportError if a job index appears more than once, naming the job, the files
/// and lines, and whether the rows agree apart from timing.
void checkNoDuplicateJobs(const std::vector<TrialRow>& rows);

/// Throws ReportError if any job of 0..jobs_total-1 is missing, listing the first few.
void checkNoMissingJobs(const std::vector<TrialRow>& rows);

/// Sorts rows by job index.
void sortByJob(std::vector<TrialRow>& rows);

/// Job indices of 0..jobs_total-1 that no row has.
std::vector<long> missingJobs(const std::vector<TrialRow>& rows);

// ---------------------------------------------------------------------------------------
// Summary

/// How a convergence study's literal deficit behaves toward the fine end (ε → 0 or rate
/// → ∞).  `deficit` runs from the coarsest setting to the finest.
struct Trend {
  enum class Kind { tends_to_zero, does_not_tend_to_zero, zero, undetermined };
  Kind kind = Kind::undetermined;
  std::string dominant;  ///< "Pi" or "W_rot" when the deficit does not tend to zero
  std::string words;     ///< e.g. "does not tend to zero: dominated by W_rot (1.1 J ...)"
};

/// "tends to zero" iff the deficit never rises from one setting to the next finer one
/// and its value at the finest is below 10 % of the coarsest; else "does not tend to
/// zero: dominated by" the larger of Π and W_rot at the finest setting (W_rot only if
/// `W_rot_applies`, i.e. the law's literal claim involves it).  All zero: "zero".
/// Fewer than two settings: "undetermined".  Values in J.
Trend classifyTrend(const std::vector<double>& deficit, double Pi_finest, double W_rot_finest,
                    bool W_rot_applies);

/// summary.json for a set of rows (any order; one run; no duplicate jobs).  Layout:
///   suite, master_seed, version, versions, integrator(s), accuracy/accuracies,
///   jobs_total, rows, complete, missing_jobs,
///   gating_passed, gating_failures [...], errors (count),
///   groups [...]   per law × (mode, pss, eps, rate_hz, integrator, accuracy) × family,
///                  study "main": trials, ok, errors [...], checks {...}, literal {...},
///                  gas {...}, worst_V_ratio
///   studies [...]  per law × study ("eps"|"rate") × the other settings: points from
///                  coarse to fine with mean literal deficit, Π, W_rot [J], and the trend.
/// Groups and studies appear in the order of their first job.
Json summarise(std::vector<TrialRow> rows);

// ---------------------------------------------------------------------------------------
// Report and plots

struct ReportOptions {
  bool plots = true;                ///< write OUT/plots/ and run gnuplot
  std::string gnuplot = "gnuplot";  ///< the command (tests point it at a missing one)
  std::vector<std::string> notes;   ///< extra lines for the top of report.md
};

/// What writePlots did: PNGs written (per law, path relative to OUT) and problems.
struct PlotOutcome {
  bool requested = false;
  bool gnuplot_found = false;
  std::map<std::string, std::string> png_by_law;
  std::vector<std::string> problems;  ///< e.g. "gnuplot not found: plots skipped"
};

/// Writes OUT/plots/<law>.dat and <law>.gp for every law with a convergence study and
/// runs gnuplot on them (log-log literal deficit, |Π|, |W_rot| against ε and rate, one
/// panel per study).  Never throws for gnuplot's absence or failure: see the outcome.
PlotOutcome writePlots(const Json& summary, const fs::path& out_dir, const ReportOptions& options);

/// report.md from a summary.  `rows` give the timing section only; `notes` (warnings,
/// provenance) go to the top.
std::string renderReport(const Json& summary, const std::vector<TrialRow>& rows,
                         const PlotOutcome& plots, const std::vector<std::string>& notes);

/// Writes rows, sorted by job, one verbatim line each.
void writeTrialsJsonl(std::vector<TrialRow> rows, const fs::path& file);

/// Summarises the rows of one run and writes OUT/summary.json, OUT/report.md and
/// OUT/plots/ (not trials.jsonl).  Refuses rows of different runs and duplicate jobs; a
/// subset of the jobs is allowed (a shard).  Returns the summary.
Json writeReport(std::vector<TrialRow> rows, const fs::path& out_dir,
                 const ReportOptions& options = {});

struct MergeResult {
  std::size_t rows = 0;
  std::vector<std::string> warnings;
  Json summary;
};

/// `walker verify merge DIR... --out OUT`: reads DIR/trials.jsonl of every shard, refuses
/// mixed runs, duplicate jobs and gaps, and writes OUT/trials.jsonl (sorted by job),
/// OUT/summary.json, OUT/report.md and OUT/plots/.  OUT must not be one of the DIRs.
MergeResult mergeShards(const std::vector<fs::path>& dirs, const fs::path& out_dir,
                        const MergeOptions& merge_options = {},
                        const ReportOptions& report_options = {});

}  // namespace walker::report
