// The verification runner: plans a suite's jobs, runs them on a thread pool (one System
// per trial, so one per thread at a time; with VerifyOptions::worker each job in a process
// of its own, which the thread waits on and kills at the job's wall budget), checks each trial and writes one row per trial
// (verification/suite/trial_row.hpp).  Results do not depend on the thread count or on sharding:
// every trial is seeded from the master seed and its index alone, and rows are written in
// job order.
//
// Output directory (OUT):
//   trials.partial.jsonl  rows as they finish (any order), while the suite runs; kept when
//                         the run is interrupted or the disk fills, and read by --resume
//   trials.jsonl          every row, in job order, when the run is complete
//   plan.json             the jobs and the options that produced them (plan.hpp), written
//                         before the first job; merge and --resume check the rows by it
//   timing.jsonl          {"job", "wall_seconds"} per row (timing is kept out of the rows,
//                         so that equal runs give byte-identical rows)
//   summary.json, report.md, plots/   (verification/report/report.hpp)
// A new run first removes an older run's summary.json, report.md and trials.jsonl, so that
// nothing stale is left beside new rows.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include <walker/model/morphology.hpp>
#include <walker/verification/simulation/run_spec.hpp>
#include <walker/verification/suite/plan.hpp>
#include <walker/verification/suite/suite.hpp>
#include <walker/verification/suite/trial_row.hpp>

namespace walker::verify {

/// A random initial state drawn from a family (docs/theory.md section 5).
struct InitialState {
  std::vector<double> q;        ///< joint angles, paper order [rad]
  std::vector<double> qdot;     ///< joint rates [rad/s]
  double rpy[3] = {0, 0, 0};    ///< base roll, pitch, yaw [rad]
  double w[3] = {0, 0, 0};      ///< base angular velocity in G [rad/s]
  double v[3] = {0, 0, 0};      ///< base velocity in G [m/s]
  double lift = 0;              ///< lowest foot above touching [m]
};

/// The one start perturbation (a family's draw below, `walker simulate --perturb`, the
/// benchmarks' stance start): each joint angle the posture's plus a uniform draw in ±dq,
/// clamped to the joint's limits, then each joint rate a uniform draw in ±dqdot, in joint
/// order; the base unmoved.  The generator is advanced by exactly these 2n draws.
InitialState perturbedJoints(const model::Morphology& m, SplitMix64& rng, double dq, double dqdot);

/// Draws the initial state of a trial (the generator is advanced by exactly the draws):
/// perturbedJoints by the family's joint range and rate, then the base.
InitialState drawInitialState(const Family& f, const model::Morphology& m, SplitMix64& rng);

/// The run specification of a job (its configuration, the suite's budgets, and for a
/// tracking law the sinusoids drawn from the trial's generator `rng`, which is advanced
/// by exactly those draws).  runJob runs verify::runSetup of it.
RunSpec jobSpec(const Suite& suite, const model::Morphology& m, const Job& job, SplitMix64& rng);

/// How one job runs beyond the suite: what to do with each sample, when to stop, and the
/// test seams.
struct JobRun {
  /// Called with every output sample (e.g. to write the trial's trajectory).
  std::function<void(const sim::Sample&)> on_sample;
  /// Set from another thread to stop the trial (it then ends as an error row).
  const std::atomic<bool>* cancel = nullptr;
  /// The start to run instead of the family's random draw (walker falsify: a point of the
  /// family's box).  The trial's generator is still advanced by the draw, so that a
  /// tracking law's reference is the job's.  Applied as the family's start applies a draw
  /// (an equilibrium start re-solves the base on the offsets).
  std::optional<InitialState> initial;
  /// The start as the State itself (every generalized coordinate and speed of the model,
  /// Simbody's order): set instead of applying any start, so that a recorded start is
  /// replayed exactly (walker simulate --initial).  `initial` then only names it in the row.
  std::optional<std::pair<std::vector<double>, std::vector<double>>> exact_start;
  /// Called with the State's q and u once the start is applied, before the run.
  std::function<void(const std::vector<double>& q, const std::vector<double>& u)> on_start;
  /// Seams for tests only (not reachable from the command line): change the host's
  /// options (e.g. a wrong law through evaluate_override) or the law's description of
  /// itself (e.g. a wrong claim) before the trial runs.
  std::function<void(host::HostOptions&)> host_seam;
  std::function<void(control::LawInfo&)> law_seam;
};

/// Runs one job to its row (never throws for a failing trial: that is an error row).  The
/// row's run identity (jobs_total, suite, master seed, version) is filled too.
TrialRow runJob(const Suite& suite, const model::Morphology& morph, const Job& job,
                const JobRun& run = {});

/// A job's row before it runs: its identity (job, suite, master seed, version, study, law,
/// configuration, family, trial, seed, an experiment's words), as the plan fixes it.
/// Its gains are the suite's controller's for `morph` (configGains).
TrialRow plannedRow(const Suite& suite, const model::Morphology& morph, const Job& job);

struct VerifyOptions;

/// The plan of a run (plan.hpp): every job of `jobs` (the whole suite, not the shard), the
/// options that produced it and its digest.
Plan makePlan(const Suite& suite, const model::Morphology& morph, const std::vector<Job>& jobs,
              const VerifyOptions& opt);

struct VerifyOptions {
  std::string suite = "ci";
  std::string morphology;                 ///< a preset or model file (empty: the suite's)
  std::vector<control::LawId> laws;       ///< restrict to these (empty: the suite's)
  int trials = -1;                        ///< override every family's trial count
  bool convergence = true;                ///< run the suite's convergence studies
  std::optional<std::uint64_t> seed;      ///< override the master seed
  /// A controller file (verification/simulation/controller_file.hpp) replacing the suite's
  /// "controller" (empty: the suite's, else the robot's default gains).
  std::string controller;
  int threads = 0;                        ///< 0: the number of cores (capped at the jobs)
  int shard = 0, shards = 1;              ///< run jobs k with k mod shards == shard
  std::string out_dir = "verify-out";
  std::optional<long> job;                ///< rerun this job alone, with its trajectory
  bool resume = false;                    ///< run only the jobs missing from a partial run
  bool progress = true;                   ///< progress on stderr (a line on a terminal)
  bool verbose = false;                   ///< pass the integrators' messages through
  std::string junit;                      ///< also write JUnit XML here
  JobRun seams;                           ///< test seams only (JobRun::host_seam, law_seam)
  /// Run each job in a process of its own: this command (program and leading arguments,
  /// e.g. {"/path/to/walker", "verify-worker"}) followed by workerArguments.  Such a job
  /// is killed at its wall budget (jobWallBudget) and on interrupt, and then ends as an
  /// error row.  The program must know the laws the suite names (a registered law is
  /// registered by the worker program too).  Empty: the jobs run on threads of this
  /// process, where nothing stops a job that does not stop itself.  Not with the seams.
  std::vector<std::string> worker;
};

/// The plan `recorded` (a shard's plan.json) recomputed from the suite and options it
/// records, for its shard; nullopt with `why` set when they cannot be loaded here (a suite
/// file elsewhere, a law not registered in this program).
std::optional<Plan> recomputePlan(const Plan& recorded, std::string& why);

/// A job's wall budget in a worker process: twice the suite's max_wall_seconds (where the
/// simulation stops itself) plus 2 s, for the set-up, linearization and checks [s]; for a
/// falsification search, that for each of its 2 x budget trials.
double jobWallBudget(const Suite& suite, const Job& job);

/// The arguments after VerifyOptions::worker that run job `job` of the run `opt` describes
/// and write its row to `row_file`: --suite, --laws, --morphology, --trials, --seed,
/// --no-convergence, --controller as given, --job N, --row FILE.
std::vector<std::string> workerArguments(const VerifyOptions& opt, long job,
                                         const std::string& row_file);

/// The worker's side (`walker verify-worker ARGS`): parses workerArguments, runs the job
/// and writes its row (its run identity and plan digest filled) to the --row file.
/// Returns 0 once the row is written.  Throws std::invalid_argument for bad arguments.
/// The process is killed (SIGKILL) when the process that started it dies.
int runWorker(const std::vector<std::string>& args);

/// The suite as the options change it (laws, trials, seed, morphology, controller: read
/// here, parsed for the robot by resolveController).
Suite effectiveSuite(const VerifyOptions& opt);

/// Runs the suite; writes OUT as described above and prints the summary table to `out`.
/// Returns the exit status: 0 when every gating check passed, 1 otherwise, 130 when
/// interrupted (SIGINT or SIGTERM: the rows so far are kept and summarised as partial).
/// OUT/plan.json is written before the first job.  --resume reads OUT/plan.json and the
/// rows done (OUT/trials.partial.jsonl, else OUT/trials.jsonl), and refuses
/// (std::invalid_argument, before any job runs) another plan or shard, a row that does
/// not match the plan's job and a job given twice; with every job done it returns 0 and
/// changes nothing.
/// Throws std::invalid_argument for bad options and std::runtime_error when OUT cannot
/// be written (before any trial runs).
int runVerify(const VerifyOptions& opt, std::ostream& out);

}  // namespace walker::verify
