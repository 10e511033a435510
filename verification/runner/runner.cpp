#include <walker/verification/runner/runner.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <walker/core/constants.hpp>
#include <walker/io/files.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/report/junit.hpp>
#include <walker/verification/report/report.hpp>
#include <walker/verification/runner/messages.hpp>
#include <walker/verification/runner/runner_internal.hpp>
#include <walker/verification/runner/version.hpp>
#include <walker/verification/simulation/simulation.hpp>

namespace walker::verify {
namespace {

namespace fs = std::filesystem;
using detail::findFamily;
using detail::fixed;

std::string duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 90) return fixed(seconds, 0) + " s";
  return fixed(seconds / 60, 1) + " min";
}

// SIGINT/SIGTERM: the first signal stops the suite cleanly (the trials in flight end as
// "interrupted" and are not written); a second one ends the process at once, as the signal
// would, its temporary files removed.  The handlers are restored when the suite ends.
std::atomic<int> g_signal{0};
std::atomic<bool> g_cancel{false};
extern "C" void onSignal(int sig) {
  if (g_cancel.exchange(true)) {
    io::removeTemporaries();
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal.store(sig);
}

struct SignalGuard {
  struct sigaction old_int {}, old_term {};
  SignalGuard() {
    g_signal = 0;
    g_cancel = false;
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

}  // namespace

std::string detail::fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

int runVerify(const VerifyOptions& opt, std::ostream& out) {
  if (opt.shards < 1 || opt.shard < 0 || opt.shard >= opt.shards)
    throw std::invalid_argument("shard " + std::to_string(opt.shard) + "/" +
                                std::to_string(opt.shards) + ": expected i/K with 0 <= i < K");
  if (opt.threads < 0)
    throw std::invalid_argument("threads = " + std::to_string(opt.threads) + ": expected >= 0");
  if (opt.job && opt.resume)
    throw std::invalid_argument("--job and --resume: rerun one job, or resume a run, not both");
  if (!opt.worker.empty() && (opt.seams.host_seam || opt.seams.law_seam))
    throw std::invalid_argument("worker processes and the test seams: the seams run in this "
                                "process only");
  Suite suite = effectiveSuite(opt);
  const model::Morphology morph = model::loadMorphology(suite.morphology);
  detail::requireSuiteRobot(morph);
  resolveController(suite, morph);
  const std::vector<Job> all = planJobs(suite);
  for (const Job& j : all)  // bad suites fail before running
    if (j.study != Study::map) findFamily(suite, j.family);
  const fs::path dir = opt.out_dir;
  TrialRow identity;
  identity.suite = suite.name;
  identity.master_seed = suite.master_seed;
  identity.version = buildVersion();
  identity.jobs_total = static_cast<long>(all.size());
  const Plan plan = makePlan(suite, morph, all, opt);
  auto stamp = [&](TrialRow& r) {
    r.jobs_total = identity.jobs_total;
    r.plan = plan.digest;
  };

  // One job again, with its trajectory: the worst trial of a report can be looked at.
  if (opt.job) {
    if (*opt.job < 0 || *opt.job >= static_cast<long>(all.size()))
      throw std::invalid_argument("--job " + std::to_string(*opt.job) + ": the suite has jobs 0.." +
                                  std::to_string(all.size() - 1));
    io::ensureWritableDirectory(dir);
    const io::DirectoryLock lock(dir, "walker verify --job " + std::to_string(*opt.job));
    const Job& job = all[static_cast<std::size_t>(*opt.job)];
    std::ostringstream csv;
    std::unique_ptr<sim::CsvWriter> writer;
    std::unique_ptr<model::WalkerModel> layout;  // the CSV's column names
    layout = std::make_unique<model::WalkerModel>(morph);
    layout->finalize();
    writer = std::make_unique<sim::CsvWriter>(csv, *layout, job.law);
    JobRun run = opt.seams;
    run.on_sample = [&](const sim::Sample& s) { writer->write(s); };
    TrialRow row = runJob(suite, morph, job, run);
    stamp(row);
    const std::string stem = "job-" + std::to_string(job.index);
    io::writeFileAtomically(dir / (stem + ".csv"), csv.str());
    io::writeFileAtomically(dir / (stem + ".jsonl"), toJsonLine(row) + "\n");
    out << "job " << job.index << ": " << row.law << ", " << toString(row.study) << ", family " << row.family
        << ", trial " << row.trial << ", seed " << row.seed << ": "
        << (row.ok ? "finished" : "ERROR: " + row.error) << "\n";
    for (CheckId id : row.checks.ids()) {
      const CheckResult& c = *row.findCheck(id);
      out << "  " << checkInfo(id).name << ": " << (c.pass ? "pass" : "FAIL") << " (margin " << c.margin
          << (c.gating ? ", gating" : "") << ")" << (c.detail.empty() ? "" : ": " + c.detail)
          << "\n";
    }
    if (!control::isBuiltinLaw(job.law)) out << "  " << registeredLawNote(job.law) << "\n";
    out << "Wrote " << (dir / (stem + ".csv")).string() << " (trajectory) and "
        << (dir / (stem + ".jsonl")).string() << " (row)\n";
    return row.gating_passed ? 0 : 1;
  }

  std::vector<Job> jobs;
  for (const Job& j : all)
    if (j.index % opt.shards == opt.shard) jobs.push_back(j);

  io::ensureWritableDirectory(dir);
  const io::DirectoryLock lock(dir, "walker verify --suite " + suite.name);
  // The JUnit file is opened now, so that a target it cannot be (a device, a directory)
  // is refused before the suite runs.
  std::optional<io::AtomicFile> junit_file;
  if (!opt.junit.empty()) junit_file.emplace(opt.junit);
  const fs::path partial_file = dir / "trials.partial.jsonl";
  std::vector<std::string> notes;
  std::vector<TrialRow> done;
  if (opt.resume) {
    bool complete = false;
    done = detail::readDone(dir, plan, complete, notes);
    std::set<long> have;
    for (const TrialRow& r : done) have.insert(r.job);
    std::vector<Job> rest;
    for (const Job& j : jobs)
      if (!have.count(j.index)) rest.push_back(j);
    if (complete && rest.empty()) {
      out << "nothing to resume: " << (jobs.size() == 1 ? "the " : "all ") << jobs.size()
          << (jobs.size() == 1 ? " job is" : " jobs are") << " done ("
          << (dir / "trials.jsonl").string() << ")\n";
      return 0;
    }
    jobs = rest;
    notes.push_back("resumed: " + std::to_string(done.size()) + " rows from an earlier run, " +
                    std::to_string(jobs.size()) + " jobs run now");
  }
  // The plan first: merge and a later --resume check every row against it.
  writePlan(plan, dir / "plan.json");
  // Nothing of an older run may stand beside the new rows.
  for (const char* stale : {"summary.json", "report.md", "trials.jsonl", "timing.jsonl"}) {
    std::error_code ec;
    fs::remove(dir / stale, ec);
  }
  // The partial file holds the rows already done (resume) and then the new ones.
  {
    std::string text;
    for (const TrialRow& r : done) text += r.text + "\n";
    io::writeFileAtomically(partial_file, text);
  }
  std::ofstream partial(partial_file, std::ios::app);

  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = static_cast<int>(std::max<std::size_t>(
      1, std::min<std::size_t>(jobs.size(), opt.threads > 0 ? opt.threads : hw)));
  double sim_seconds = 0;
  for (const Job& j : jobs) sim_seconds += j.config.spec.duration;
  // The pace measured on this project's 2-core machine, about 0.5 simulated seconds per
  // wall second per thread across the laws; the estimate is refined from the first jobs.
  constexpr double kPace = 0.5;
  char line[300];
  std::snprintf(line, sizeof line,
                "walker verify: suite %s, %zu job%s (%.0f simulated s) on %d thread%s; about "
                "%s at the usual pace\n",
                suite.name.c_str(), jobs.size(), jobs.size() == 1 ? "" : "s", sim_seconds,
                threads, threads == 1 ? "" : "s",
                duration(sim_seconds / kPace / threads).c_str());
  out << line << std::flush;

  SignalGuard signals;
  std::vector<TrialRow> rows(jobs.size());
  std::vector<bool> have(jobs.size(), false);
  std::atomic<std::size_t> next{0}, finished{0};
  std::atomic<double> sim_done{0};
  std::atomic<bool> write_failed{false};
  std::mutex io;
  long unattributed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  StderrCapture capture(opt.verbose, [&](double, const std::string&) {
    std::lock_guard<std::mutex> lock(io);
    ++unattributed;  // counted per trial from the integrator's own statistics
  });
  const bool tty = ::isatty(2);
  auto progressLine = [&](bool final) {
    const std::size_t k = finished;
    const double el = elapsed();
    const double pace = sim_done > 0 ? sim_done / el : kPace * threads;
    const double eta = (sim_seconds - sim_done) / std::max(pace, 1e-9);
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s[%zu/%zu] %s elapsed, ETA %s%s", tty ? "\r" : "", k,
                  jobs.size(), duration(el).c_str(), final ? "0 s" : duration(eta).c_str(),
                  tty ? "    " : "\n");
    capture.write(buf);
  };
  std::atomic<bool> all_done{false};
  std::thread progress;
  if (opt.progress) {
    progress = std::thread([&] {
      double last = 0;
      while (!all_done) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        const double el = elapsed();
        if (el - last >= (tty ? 1.0 : 10.0)) {
          progressLine(false);
          last = el;
        }
      }
    });
  }
  // A job in a process of its own (VerifyOptions::worker): its row, or nothing when the
  // run was interrupted (not a result).
  auto inWorker = [&](const Job& job) {
    return detail::runInWorker(opt, suite, morph, plan, stamp, dir, capture, g_cancel, job);
  };
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size() && !g_cancel; i = next++) {
      TrialRow row;
      if (!opt.worker.empty()) {
        std::optional<TrialRow> r = inWorker(jobs[i]);
        if (!r) break;  // interrupted: not a result
        row = std::move(*r);
      } else {
        JobRun run = opt.seams;
        run.cancel = &g_cancel;
        row = runJob(suite, morph, jobs[i], run);
        stamp(row);
        if (row.interrupted) break;  // not a result
      }
      std::lock_guard<std::mutex> lock(io);
      partial << toJsonLine(row) << "\n" << std::flush;
      if (!partial) {
        write_failed = true;
        g_cancel = true;
        break;
      }
      rows[i] = std::move(row);
      have[i] = true;
      sim_done = sim_done + jobs[i].config.spec.duration;
      ++finished;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      notes.push_back("could start only " + std::to_string(t) + " of " + std::to_string(threads) +
                      " threads (" + e.what() + ")");
      break;
    }
  }
  if (pool.empty()) worker();  // no thread could start: run the jobs here
  for (auto& t : pool) t.join();
  all_done = true;
  if (progress.joinable()) progress.join();
  if (opt.progress) {
    progressLine(true);
    if (tty) capture.write("\n");
  }
  partial.close();

  std::vector<TrialRow> result = done;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (have[i]) result.push_back(rows[i]);
  std::sort(result.begin(), result.end(),
            [](const TrialRow& a, const TrialRow& b) { return a.job < b.job; });
  const double wall = elapsed();
  if (write_failed)
    throw std::runtime_error("cannot write " + partial_file.string() + " (disk full?): the " +
                             std::to_string(result.size()) + " rows written before are kept "
                             "in it; free space and rerun with --resume");
  const bool interrupted = g_signal != 0;
  long messages = 0;
  for (const TrialRow& r : result) messages += r.integrator_messages;
  report::ReportOptions ro;
  ro.notes = notes;
  for (control::LawId id : suite.laws)
    if (!control::isBuiltinLaw(id)) ro.notes.push_back(registeredLawNote(id));
  std::snprintf(line, sizeof line, "Ran %zu trials in %.1f s on %d thread(s) (%.2f trials/s)%s.",
                result.size() - done.size(), wall, threads,
                (result.size() - done.size()) / std::max(wall, 1e-9),
                opt.shards > 1 ? (", shard " + std::to_string(opt.shard) + "/" +
                                  std::to_string(opt.shards)).c_str()
                               : "");
  ro.notes.push_back(line);
  if (interrupted) {
    ro.notes.push_back("INTERRUPTED by signal " + std::to_string(g_signal.load()) + ": " +
                       std::to_string(result.size()) + " of " +
                       std::to_string(jobs.size() + done.size()) +
                       " jobs done; rerun with --resume to run the rest");
    ro.interrupted = true;
  }
  if (unattributed > 0 && !opt.verbose)
    ro.notes.push_back("the integrators printed " + std::to_string(unattributed) +
                       " messages (captured, not shown; --verbose shows them)");
  // Complete: every row in job order, the timing beside them; the partial file goes.
  if (!interrupted) detail::writeFinishedRun(dir, result, partial_file);
  // Rows as read back (their text is what the report and merge see).
  std::vector<TrialRow> parsed;
  for (const TrialRow& r : result) {
    TrialRow p =
        parseRow(r.text.empty() ? toJsonLine(r) : r.text, "row of job " + std::to_string(r.job));
    p.wall_seconds = r.wall_seconds;
    parsed.push_back(std::move(p));
  }
  const report::Json summary = report::writeReport(parsed, dir, ro);
  if (junit_file) {
    junit_file->stream() << junitXml(parsed);
    junit_file->commit();
  }
  report::printSummaryTable(summary, out);
  out << line << "\n";
  if (messages > 0)
    out << "CPodes hit its step limit " << messages << " times (" << sim::kInternalStepLimit
        << " steps without reaching the next output); the trials recovered or are error rows.\n";
  out << "Wrote " << dir.string() << "/" << (interrupted ? "trials.partial.jsonl" : "trials.jsonl")
      << ", summary.json, report.md" << (opt.junit.empty() ? "" : ", " + opt.junit) << "\n";
  if (interrupted) return 130;
  return summary.value("gating_passed", false) ? 0 : 1;
}

}  // namespace walker::verify
