// The output directory's rows (runner_internal.hpp): reading an earlier run's for
// --resume, and a finished run's trials.jsonl and timing.jsonl.
#include <walker/verification/runner/runner_internal.hpp>
#include <walker/verification/runner/version.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <walker/core/constants.hpp>
#include <walker/io/files.hpp>

namespace walker::verify {
namespace {

namespace fs = std::filesystem;

/// The JSON line of timing.jsonl.
std::string timingLine(const TrialRow& r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "{\"job\":%ld,\"wall_seconds\":%.6g}", r.job, r.wall_seconds);
  return buf;
}

}  // namespace

/// The rows an earlier run in `dir` has done, for --resume: OUT/trials.partial.jsonl (an
/// interrupted run), else OUT/trials.jsonl (a finished one: `complete` is set).  Every row
/// must belong to `plan` (plan.hpp planMismatch) and to this version, and no job may come
/// twice; OUT/plan.json must be this plan, of this shard.  Throws std::invalid_argument
/// naming the file, the line and the first mismatch, before any job runs.
std::vector<TrialRow> detail::readDone(const fs::path& dir, const Plan& plan, bool& complete,
                               std::vector<std::string>& notes) {
  complete = false;
  std::vector<TrialRow> rows;
  std::error_code ec;
  auto exists = [&](const fs::path& p) { return fs::exists(fs::symlink_status(p, ec)); };
  const fs::path partial = dir / "trials.partial.jsonl", finished = dir / "trials.jsonl",
                 plan_file = dir / "plan.json";
  const bool have_partial = exists(partial);
  if (!have_partial && !exists(finished)) return rows;
  const fs::path file = have_partial ? partial : finished;
  const std::string shard = std::to_string(plan.shard) + "/" + std::to_string(plan.shards);
  if (!exists(plan_file))
    throw std::invalid_argument("--resume: " + file.string() + " has no " + plan_file.string() +
                                " beside it (a run of an older version?): its rows cannot be "
                                "checked against a plan; rerun without --resume");
  Plan old;
  try {
    old = readPlan(plan_file);
  } catch (const RowError& e) {
    throw std::invalid_argument(std::string("--resume: ") + e.what());
  }
  if (old.shard != plan.shard || old.shards != plan.shards)
    throw std::invalid_argument(
        "--resume --shard " + shard + ": " + plan_file.string() + " is the plan of shard " +
        std::to_string(old.shard) + "/" + std::to_string(old.shards) + " (resume it with --shard " +
        std::to_string(old.shard) + "/" + std::to_string(old.shards) + ", or give another --out)");
  if (old.digest != plan.digest) {
    const std::string why = planDifference(plan, old);
    throw std::invalid_argument("--resume: " + plan_file.string() + " is another plan (digest " +
                                old.digest + "; this run's is " + plan.digest + "): " +
                                (why.empty() ? "the suite's jobs differ" : why));
  }
  std::vector<std::string> lines;
  {
    std::istringstream in(io::readRegularFile(file.string(), kMaxRunFileBytes));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(i + 1);
    TrialRow r;
    try {
      r = parseRow(lines[i], where);
    } catch (const RowError& e) {
      if (!have_partial || i + 1 != lines.size())
        throw std::invalid_argument(std::string("--resume: ") + e.what());
      notes.push_back(std::string("dropped the partial file's last line, cut short by the "
                                  "interruption: ") + e.what());
      continue;
    }
    if (r.version != buildVersion())
      throw std::invalid_argument("--resume: " + where + ": version " + r.version +
                                  ", but this is version " + buildVersion() +
                                  " (rows of other code are not resumed)");
    const std::string m = planMismatch(r, plan);
    if (!m.empty())
      throw std::invalid_argument("--resume: " + where + ": " + m +
                                  " (the row does not belong to this run's plan)");
    rows.push_back(std::move(r));
  }
  try {
    refuseDuplicateRows(rows);
  } catch (const RowError& e) {
    throw std::invalid_argument(std::string("--resume: ") + e.what());
  }
  complete = !have_partial;
  return rows;
}

void detail::writeFinishedRun(const fs::path& dir, const std::vector<TrialRow>& result,
                              const fs::path& partial_file) {
  std::string text, timing;
  for (const TrialRow& r : result) {
    text += (r.text.empty() ? toJsonLine(r) : r.text) + "\n";
    if (std::isfinite(r.wall_seconds)) timing += timingLine(r) + "\n";
  }
  io::writeFileAtomically(dir / "trials.jsonl", text);
  io::writeFileAtomically(dir / "timing.jsonl", timing);
  std::error_code ec;
  fs::remove(partial_file, ec);
}

}  // namespace walker::verify
