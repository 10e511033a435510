// What the files of the runner (runner.hpp) share; not installed, not an API.
//
// The runner is one job a file:
//   runner_plan.cpp    planning: the effective suite, each job's start, specification and
//                      planned row, the plan and its recomputation
//   runner_job.cpp     one job run in this process: the trial, its checks and its row
//   runner_worker.cpp  a job in a worker process: its arguments, its wall budget, the
//                      worker's side (walker verify-worker) and the runner's
//   runner_files.cpp   the output directory's rows: --resume's reading, the finished run's
//                      trials.jsonl and timing.jsonl
//   runner.cpp         the run loop: runVerify, the thread pool, signals, progress, report
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <walker/verification/runner/messages.hpp>
#include <walker/verification/runner/runner.hpp>

namespace walker::verify::detail {

/// Refuses a robot with fewer than two feet (runner_plan.cpp).
void requireSuiteRobot(const model::Morphology& m);

/// The suite's family named `name`; throws std::invalid_argument naming it (runner_plan.cpp).
const Family& findFamily(const Suite& s, const std::string& name);

/// The family a job starts from (a map point: an empty one named "map") (runner_plan.cpp).
const Family& jobFamily(const Suite& suite, const Job& job);

/// `x` with `digits` digits after the point (runner.cpp).
std::string fixed(double x, int digits);

/// A job run by a worker process of `opt.worker` (runner_worker.cpp): its row, or nothing
/// when `cancel` killed it (an interrupted run: not a result).  A worker that failed, timed
/// out or wrote a row not of `plan` gives an error row (the planned row, stamped).
std::optional<TrialRow> runInWorker(const VerifyOptions& opt, const Suite& suite,
                                    const model::Morphology& morph, const Plan& plan,
                                    const std::function<void(TrialRow&)>& stamp,
                                    const std::filesystem::path& dir, StderrCapture& capture,
                                    std::atomic<bool>& cancel, const Job& job);

/// The rows an earlier run in `dir` has done, for --resume (runner_files.cpp).
std::vector<TrialRow> readDone(const std::filesystem::path& dir, const Plan& plan,
                               bool& complete, std::vector<std::string>& notes);

/// A finished run's files (runner_files.cpp): OUT/trials.jsonl (every row, in job order),
/// OUT/timing.jsonl, and the partial file removed.
void writeFinishedRun(const std::filesystem::path& dir, const std::vector<TrialRow>& result,
                      const std::filesystem::path& partial_file);

}  // namespace walker::verify::detail
