// The far end of the verification pipeline (docs/theory.md section 5): reading the rows the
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
// - Merging checks every row against the plan (plan.hpp): each shard's DIR/plan.json must
//   be the first shard's plan, and each row the plan's job at its index, in its own shard,
//   with the plan's digest; the first mismatch is refused, naming the shard, file, line and
//   the option by which the shards' plans differ.  A shard without plan.json is refused.
//   With MergeOptions::recompute_plan the first shard's plan is recomputed from its suite
//   and options and must be the same (a changed suite or robot, an edited plan); a suite
//   that cannot be loaded here is a warning.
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
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <walker/verification/suite/plan.hpp>
#include <walker/verification/suite/trial_row.hpp>

namespace walker::report {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

/// Bad input: a malformed row, rows of different runs, a duplicate or missing job.
using ReportError = verify::RowError;
using verify::CheckResult;
using verify::Explain;
using verify::FinalState;
using verify::TrialRow;

// ---------------------------------------------------------------------------------------
// Reading

using verify::readTrials;

// ---------------------------------------------------------------------------------------
// Merging

struct MergeOptions {
  /// Merge shards built from different code (a warning instead of an error).
  bool allow_version_mismatch = false;
  /// Recomputes a plan from the suite and options it records (verify::recomputePlan: the
  /// report runs no suite code itself); nullopt, with `why` set, when the suite cannot be
  /// loaded here.  Empty: the shards' plan.json files are checked against each other only.
  std::function<std::optional<verify::Plan>(const verify::Plan&, std::string& why)>
      recompute_plan;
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
  bool interrupted = false;         ///< the run was stopped: summary and report say so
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

/// The summary table on a terminal: one line per law, configuration and family, with a
/// column per check (passed/run); the experiments; a line per convergence-study setting;
/// every gating failure (job, study, law, family, trial, check, margin, and the hint of
/// accuracyHint); and the verdict line.
void printSummaryTable(const Json& summary, std::ostream& out);

/// The fix the numbers of a failed energy balance ("physics") or "closure" suggest: its
/// tolerance is 10 accuracy max(1 J, terms), so an error that missed it by a factor
/// f = worst/tol <= 10 is an integration error: "closure missed its tolerance by 23 %
/// (1.23e-05 J against 1e-05 J at accuracy 1e-06): rerun with accuracy 1e-07 (SETTING)",
/// the accuracy divided by f rounded down to a power of ten, SETTING the suite key that
/// sets it for `study` (run "accuracy", convergence "eps_accuracy" or "rate_accuracy", the
/// experiment's run "accuracy"; "simulate": `walker simulate --accuracy`).  f > 10: not the accuracy ("... by a factor 1e+03: too
/// much for the accuracy (1e-06) to explain: a law, ledger or set-up error").  "" for
/// another check, a check that passed, or numbers that are not finite and positive.
std::string accuracyHint(const std::string& check, double worst, double tol, double accuracy,
                         const std::string& study);

struct MergeResult {
  std::size_t rows = 0;
  std::vector<std::string> warnings;
  Json summary;
};

/// `walker verify merge DIR... --out OUT`: reads DIR/plan.json and DIR/trials.jsonl of
/// every shard, refuses rows off the first shard's plan, mixed runs, duplicate jobs and
/// gaps, and writes OUT/plan.json (shard 0/1), OUT/trials.jsonl (sorted by job),
/// OUT/summary.json, OUT/report.md and OUT/plots/.  OUT must not be one of the DIRs.
MergeResult mergeShards(const std::vector<fs::path>& dirs, const fs::path& out_dir,
                        const MergeOptions& merge_options = {},
                        const ReportOptions& report_options = {});

}  // namespace walker::report
