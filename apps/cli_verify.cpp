// walker verify, walker verify merge and walker falsify: their options into the
// verification's records (VerifyOptions, MergeOptions, FalsifyOptions), checked, then
// verify::runVerify, report::mergeShards and verify::runFalsify.
#include <walker/apps/cli.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <walker/controller/law_table.hpp>
#include <walker/verification/report/report.hpp>
#include <walker/verification/simulation/run_limits.hpp>

namespace walker::cli {
namespace {

/// Parses a whole number: digits only, no sign, no suffix, at most max.
std::optional<long> wholeNumber(const std::string& s, long max) {
  if (s.empty() || s.size() > 18 || s.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const long v = std::stol(s);
  if (v > max) return std::nullopt;
  return v;
}

/// --shard i/K: two whole numbers, 0 <= i < K.
void parseShard(const std::string& s, verify::VerifyOptions& vo) {
  const auto slash = s.find('/');
  const std::optional<long> i =
      slash == std::string::npos ? std::nullopt : wholeNumber(s.substr(0, slash), 1000000);
  const std::optional<long> k =
      slash == std::string::npos ? std::nullopt : wholeNumber(s.substr(slash + 1), 1000000);
  if (!i || !k || *k < 1 || *i >= *k)
    throw std::invalid_argument(
        "--shard '" + s + "': expected i/K with whole numbers 0 <= i < K <= 1000000, e.g. 0/4");
  vo.shard = static_cast<int>(*i);
  vo.shards = static_cast<int>(*k);
}

}  // namespace

FalsifyCommand::FalsifyCommand(CLI::App& app) {
  cmd = app.add_subcommand(
      "falsify", "Search a suite family's box of starts for the one that breaks a claim, "
                 "beside random sampling at the same budget (verification/runner/falsify.hpp)");
  cmd->add_option("--law", options.law, "control law id")->required();
  cmd->add_option("--claim", options.claim, "literal or gas")->capture_default_str();
  cmd->add_option("--family", options.family, "the suite family whose box of starts is searched");
  cmd->add_option("--experiment", options.experiment,
                  "an experiment of the suite: its run configuration and its family");
  cmd->add_option("--suite", options.suite, "compiled-in suite (ci, full, realistic) or suite file")
      ->capture_default_str();
  cmd->add_option("--budget", options.budget, "simulations per method")->capture_default_str();
  cmd->add_option("--threads", options.threads,
                  "threads (2 or more: random sampling beside the search)")
      ->capture_default_str();
  cmd->add_option("--seed", seed, "seed of the search and of random sampling")
      ->capture_default_str();
  cmd->add_option("--out", options.out_dir, "output directory")->capture_default_str();
  cmd->add_flag("--no-random", no_random, "skip the random-sampling baseline");
}

int FalsifyCommand::run() {
  options.seed = parseSeed("--seed", seed);
  options.random = !no_random;
  return verify::runFalsify(options, std::cout);
}

VerifyCommand::VerifyCommand(CLI::App& app) {
  cmd = app.add_subcommand(
      "verify",
      "Run the verification suite: checks of the paper's claims over seeded random trials");
  suite_opt =
      cmd->add_option("--suite", options.suite, "ci, full, realistic, or a suite JSON file")
          ->capture_default_str();
  addEnumOption(cmd, "--tier", tier, "realistic: the realistic robot's suite (sampled, sensors, "
                                    "actuator limits; a rate, GAF and torque-limit sweep; "
                                    "its claims do not gate)");
  cmd->add_option("--morphology", options.morphology,
                  "preset name or model file, e.g. from model import-urdf (default: the suite's)");
  cmd->add_option("--laws", laws, "comma-separated law ids (default: the suite's)");
  cmd->add_option("--controller", options.controller,
                  "controller JSON file, as simulate takes: the gains and law (36)'s parameters "
                  "of every job (default: the suite's \"controller\", else the robot's)");
  trials_opt =
      cmd->add_option("--trials", options.trials, "trials per family (default: the suite's)");
  seed_opt = cmd->add_option("--seed", seed, "master seed (default: the suite's)");
  threads_opt =
      cmd->add_option("--threads", options.threads,
                      "jobs at once, each in its own process (default: the number of cores)");
  shard_opt = cmd->add_option("--shard", shard,
                                    "run only shard i of K, as i/K (jobs k with k mod K == i)");
  cmd->add_option("--out", options.out_dir, "output directory")->capture_default_str();
  cmd->add_flag("--no-convergence", no_convergence, "skip the suite's convergence studies");
  job_opt = cmd->add_option("--job", job,
                                  "rerun job N of the suite alone and write its trajectory "
                                  "(OUT/job-N.csv) and row (OUT/job-N.jsonl)");
  cmd->add_flag("--resume", options.resume,
                "run only the jobs missing from an earlier run in OUT (same options: its "
                "plan.json and rows are checked against this run's plan first)");
  cmd->add_flag("--quiet", quiet, "no progress lines");
  cmd->add_flag("--verbose", options.verbose, "show the integrators' own messages as they come");
  cmd->add_option("--junit", options.junit, "also write JUnit XML (a test case per trial and check)");
  merge = cmd->add_subcommand("merge", "Combine shard outputs (refuses rows off the plan, duplicates and gaps)");
  merge->add_option("dirs", merge_dirs, "shard output directories")->required();
  merge->add_option("--out", merge_out, "output directory")->required();
  merge->add_flag("--allow-version-mismatch", merge_any_version,
                  "merge rows of different builds (a warning, and summary.json lists the versions)");
}

int VerifyCommand::run(const std::vector<std::string>& plugins) {
  if (*merge) {
    std::vector<std::filesystem::path> dirs(merge_dirs.begin(), merge_dirs.end());
    report::MergeOptions mo;
    mo.recompute_plan = verify::recomputePlan;
    mo.allow_version_mismatch = merge_any_version;
    const auto r = report::mergeShards(dirs, merge_out, mo);
    for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
    std::cout << "merged " << r.rows << " rows into " << merge_out << "\n";
    return r.summary.value("gating_passed", false) ? 0 : 1;
  }
  if (!laws.empty()) {
    std::stringstream ss(laws);
    for (std::string id; std::getline(ss, id, ',');) {
      const control::LawId law = control::parseLawId(id);
      if (std::find(options.laws.begin(), options.laws.end(), law) != options.laws.end())
        throw std::invalid_argument("--laws " + laws + ": " + id +
                                    " is listed twice (each law's trials would count twice)");
      options.laws.push_back(law);
    }
  }
  if (*seed_opt) options.seed = parseSeed("--seed", seed);
  if (tier == verify::Tier::realistic && !*suite_opt) options.suite = "realistic";
  options.convergence = !no_convergence;
  options.progress = !quiet;
  if (*job_opt) options.job = job;
  if (*trials_opt && !(options.trials >= 0 && options.trials <= verify::limits::kMaxTrials))
    throw std::invalid_argument("--trials " + std::to_string(options.trials) +
                                ": expected an integer in [0, " +
                                std::to_string(verify::limits::kMaxTrials) + "] (per family)");
  if (*threads_opt && options.threads < 1)
    throw std::invalid_argument("--threads " + std::to_string(options.threads) +
                                ": expected an integer >= 1");
  if (*shard_opt) parseShard(shard, options);
  if (const double jobs = verify::plannedJobCount(verify::effectiveSuite(options));
      jobs > verify::limits::kMaxJobs) {
    std::ostringstream os;
    os << "the suite with these options plans " << jobs
       << " jobs: expected at most 1e6 (fewer --trials or --laws)";
    throw std::invalid_argument(os.str());
  }
  // Each job in a process of its own (this program, `walker verify-worker`), killed at
  // its wall budget and on interrupt.  Started as /proc/self/exe, the very program that
  // runs, so that a walker rebuilt or reinstalled during a run does not end its jobs
  // ("cannot start: Permission denied" while the linker rewrote it).
  std::error_code ec;
  if (std::filesystem::exists("/proc/self/exe", ec)) {
    options.worker = {"/proc/self/exe"};
    for (const std::string& path : plugins) options.worker.insert(options.worker.end(), {"--plugin", path});
    options.worker.emplace_back("verify-worker");
  }
  return verify::runVerify(options, std::cout);
}

}  // namespace walker::cli
