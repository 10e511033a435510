// A job in a worker process of its own (runner_internal.hpp): the worker's arguments and
// wall budget, the worker's side (walker verify-worker) and the runner's.
#include <walker/verification/runner/runner.hpp>

#include <sys/prctl.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <walker/core/constants.hpp>
#include <walker/io/files.hpp>
#include <walker/io/process.hpp>
#include <walker/verification/runner/runner_internal.hpp>

namespace walker::verify {

namespace fs = std::filesystem;

double jobWallBudget(const Suite& suite, const Job& job) {
  const double trial = 2 * suite.max_wall_seconds + 2;
  if (job.falsify < 0) return trial;
  // A falsification search: its two methods' trials one after the other.
  return 2.0 * suite.falsify.at(static_cast<std::size_t>(job.falsify)).budget * trial;
}

std::vector<std::string> workerArguments(const VerifyOptions& opt, long job,
                                         const std::string& row_file) {
  std::vector<std::string> a{"--suite", opt.suite};
  if (!opt.laws.empty()) {
    std::string list;
    for (control::LawId id : opt.laws) list += std::string(list.empty() ? "" : ",") + control::toString(id);
    a.insert(a.end(), {"--laws", list});
  }
  if (!opt.morphology.empty()) a.insert(a.end(), {"--morphology", opt.morphology});
  if (opt.trials >= 0) a.insert(a.end(), {"--trials", std::to_string(opt.trials)});
  if (opt.seed) a.insert(a.end(), {"--seed", std::to_string(*opt.seed)});
  if (!opt.convergence) a.push_back("--no-convergence");
  if (!opt.controller.empty()) a.insert(a.end(), {"--controller", opt.controller});
  a.insert(a.end(), {"--job", std::to_string(job), "--row", row_file});
  return a;
}

int runWorker(const std::vector<std::string>& args) {
  // A worker does not outlive the runner that started it: a runner killed (SIGKILL, a
  // second interrupt, a crash) takes its jobs with it.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  VerifyOptions opt;
  std::optional<long> job;
  std::string row_file;
  auto whole = [](const std::string& key, const std::string& v, long long lo) {
    long long x = 0;
    std::size_t used = 0;
    try {
      x = std::stoll(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size() || v.empty() || x < lo)
      throw std::invalid_argument("verify-worker: " + key + " '" + v +
                                  "': expected a whole number >= " + std::to_string(lo));
    return x;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& key = args[i];
    if (key == "--no-convergence") {
      opt.convergence = false;
      continue;
    }
    if (i + 1 >= args.size())
      throw std::invalid_argument("verify-worker: " + key + " needs a value (or is unknown)");
    const std::string& v = args[++i];
    if (key == "--suite") {
      opt.suite = v;
    } else if (key == "--laws") {
      std::stringstream ss(v);
      for (std::string id; std::getline(ss, id, ',');) opt.laws.push_back(control::parseLawId(id));
    } else if (key == "--morphology") {
      opt.morphology = v;
    } else if (key == "--controller") {
      opt.controller = v;
    } else if (key == "--trials") {
      opt.trials = static_cast<int>(whole(key, v, 0));
    } else if (key == "--seed") {
      std::size_t used = 0;
      try {
        opt.seed = std::stoull(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || v.empty() || v[0] == '-')
        throw std::invalid_argument("verify-worker: --seed '" + v +
                                    "': expected a whole number in [0, 2^64)");
    } else if (key == "--job") {
      job = whole(key, v, 0);
    } else if (key == "--row") {
      row_file = v;
    } else {
      throw std::invalid_argument("verify-worker: unknown argument '" + key + "'");
    }
  }
  if (!job || row_file.empty())
    throw std::invalid_argument("verify-worker: --job N and --row FILE are required");
  Suite suite = effectiveSuite(opt);
  const model::Morphology morph = model::loadMorphology(suite.morphology);
  detail::requireSuiteRobot(morph);
  resolveController(suite, morph);
  const std::vector<Job> all = planJobs(suite);
  if (*job >= static_cast<long>(all.size()))
    throw std::invalid_argument("verify-worker: --job " + std::to_string(*job) +
                                ": the suite has jobs 0.." + std::to_string(all.size() - 1));
  const Plan plan = makePlan(suite, morph, all, opt);
  TrialRow row = runJob(suite, morph, all[static_cast<std::size_t>(*job)]);
  row.jobs_total = static_cast<long>(all.size());
  row.plan = plan.digest;
  io::writeFileAtomically(row_file, toJsonLine(row) + "\n");
  return 0;
}

std::optional<TrialRow> detail::runInWorker(const VerifyOptions& opt, const Suite& suite,
                                             const model::Morphology& morph, const Plan& plan,
                                             const std::function<void(TrialRow&)>& stamp,
                                             const fs::path& dir, StderrCapture& capture,
                                             std::atomic<bool>& cancel, const Job& job) {
  const double budget = jobWallBudget(suite, job);
  const fs::path row_file = dir / (".worker-job-" + std::to_string(job.index) + ".jsonl");
  std::vector<std::string> argv = opt.worker;
  for (std::string& a : workerArguments(opt, job.index, row_file.string()))
    argv.push_back(std::move(a));
  io::ProgramOptions po;
  po.capture_output = true;
  po.timeout_seconds = budget;
  po.cancel = &cancel;
  const io::ProgramResult pr = io::runProgram(argv, po);
  std::error_code ec;
  std::string text;
  if (pr.ok()) {
    try {
      text = io::readRegularFile(row_file.string(), kMaxRunFileBytes);
    } catch (const std::exception& e) {
      text.clear();
    }
  }
  fs::remove(row_file, ec);
  if (opt.verbose && !pr.output.empty()) capture.write(pr.output);
  // Killed on interrupt, or by the terminal's SIGINT that reached this process too.
  if (pr.cancelled) return std::nullopt;
  if (pr.signal == SIGINT || pr.signal == SIGTERM) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (cancel) return std::nullopt;
  }
  TrialRow row;
  std::string failure;
  if (pr.ok()) {
    try {
      row = parseRow(text, "the row of job " + std::to_string(job.index) + "'s worker");
      const std::string m = planMismatch(row, plan);
      if (!m.empty()) failure = "the worker's row is not the job's: " + m;
    } catch (const RowError& e) {
      failure = std::string("the worker's row: ") + e.what();
    }
  } else if (pr.timed_out) {
    failure = "killed at its wall budget (" + detail::fixed(budget, 1) +
              " s: twice the suite's max_wall_seconds plus 2 s)";
  } else {
    std::string last = pr.output;
    while (!last.empty() && last.back() == '\n') last.pop_back();
    if (const auto nl = last.rfind('\n'); nl != std::string::npos) last = last.substr(nl + 1);
    failure = "its worker process ended with " + pr.describe() +
              (last.empty() ? "" : ": " + last.substr(0, 300));
  }
  if (!failure.empty()) {
    row = plannedRow(suite, morph, job);
    stamp(row);
    row.ok = false;
    row.error = failure;
    row.gating_passed = false;
    row.text.clear();
  }
  row.wall_seconds = pr.wall_seconds;
  return row;
}

}  // namespace walker::verify
