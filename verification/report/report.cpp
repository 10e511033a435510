// Writing the report's files (report.hpp): writeReport (summary.json, report.md and
// plots/ of one run), mergeShards (the same for shards read and merged, and their
// trials.jsonl) and writeTrialsJsonl.  The other jobs are in report_*.cpp
// (report_internal.hpp lists them).
#include <walker/verification/report/report.hpp>

#include <iterator>

#include <walker/io/files.hpp>
#include <walker/verification/report/report_internal.hpp>
#include <walker/verification/suite/plan.hpp>

namespace walker::report {

void detail::writeFile(const fs::path& file, const std::string& text) {
  try {
    io::writeFileAtomically(file, text);
  } catch (const io::WriteError& e) {
    throw ReportError(e.what());
  }
}

using detail::writeFile;

// =========================================================================================
// Writing

void writeTrialsJsonl(std::vector<TrialRow> rows, const fs::path& file) {
  sortByJob(rows);
  std::string text;
  for (const auto& r : rows) text += r.text + "\n";
  writeFile(file, text);
}

namespace {

Json writeSummaryAndReport(const std::vector<TrialRow>& rows, const fs::path& out_dir,
                           const ReportOptions& options, const std::vector<std::string>& notes) {
  fs::create_directories(out_dir);
  Json summary = summarise(rows);
  writeFile(out_dir / "summary.json", summary.dump(2) + "\n");
  const PlotOutcome plots = writePlots(summary, out_dir, options);
  writeFile(out_dir / "report.md", renderReport(summary, rows, plots, notes));
  return summary;
}

bool samePath(const fs::path& a, const fs::path& b) {
  std::error_code ec1, ec2;
  return fs::weakly_canonical(a, ec1) == fs::weakly_canonical(b, ec2) && !ec1 && !ec2;
}

}  // namespace

Json writeReport(std::vector<TrialRow> rows, const fs::path& out_dir,
                 const ReportOptions& options) {
  const auto warnings = checkSameRun(rows, MergeOptions{});
  checkNoDuplicateJobs(rows);
  std::vector<std::string> notes = options.notes;
  notes.insert(notes.end(), warnings.begin(), warnings.end());
  return writeSummaryAndReport(rows, out_dir, options, notes);
}

MergeResult mergeShards(const std::vector<fs::path>& dirs, const fs::path& out_dir,
                        const MergeOptions& merge_options, const ReportOptions& report_options) {
  if (dirs.empty()) throw ReportError("merge: no shard directories given");
  for (const auto& d : dirs)
    if (samePath(d, out_dir))
      throw ReportError("merge: --out " + out_dir.string() +
                        " is one of the shard directories; choose a new directory");
  for (std::size_t i = 0; i < dirs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (samePath(dirs[i], dirs[j]))
        throw ReportError("merge: the shard directory " + dirs[i].string() + " is given twice");
  std::vector<TrialRow> rows;
  std::vector<std::string> notes = report_options.notes;
  std::string provenance = "Merged from " + std::to_string(dirs.size()) + " shard director" +
                           (dirs.size() == 1 ? "y" : "ies") + ":";
  // Every shard's plan, and every row against the first shard's plan: a row must be the
  // job the plan has at its index, in its own shard, of the plan's digest.
  std::vector<verify::Plan> plans;
  for (const auto& d : dirs) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(d / "plan.json", ec))) {
      readTrials(d);  // no trials.jsonl either: it says so
      throw ReportError("merge: " + d.string() + " has no plan.json (a shard of an older "
                        "version?): its rows cannot be checked against a plan; rerun the shard");
    }
    plans.push_back(verify::readPlan(d / "plan.json"));
  }
  const verify::Plan& first = plans.front();
  MergeResult result;
  if (merge_options.recompute_plan) {
    std::string why;
    const std::optional<verify::Plan> again = merge_options.recompute_plan(first, why);
    if (!again) {
      result.warnings.push_back("the plan was not recomputed from its suite (" + why +
                                "): the rows are checked against " + first.where + " only");
    } else if (again->digest != first.digest) {
      std::string diff = "its content";
      if (again->jobs.size() != first.jobs.size()) {
        diff = std::to_string(again->jobs.size()) + " jobs, not " +
               std::to_string(first.jobs.size());
      } else {
        for (std::size_t j = 0; j < first.jobs.size() && diff == "its content"; ++j)
          for (const auto& [key, value] : again->jobs[j].items())
            if (!first.jobs[j].contains(key) || first.jobs[j].at(key) != value) {
              const auto shown = [](const Json& v) {
                return v.is_string() ? v.get<std::string>() : v.dump();
              };
              diff = "job " + std::to_string(j) + "'s " + key + " is " + shown(value) + ", not " +
                     (first.jobs[j].contains(key) ? shown(first.jobs[j].at(key)) : "absent");
              break;
            }
        if (diff == "its content" && again->morphology_digest != first.morphology_digest)
          diff = "the robot " + again->morphology + " is digest " + again->morphology_digest +
                 ", not " + first.morphology_digest;
      }
      throw ReportError("merge: " + first.where + " is plan " + first.digest +
                        ", but the plan recomputed from its suite and options is " +
                        again->digest + " (" + diff +
                        "): the suite or the robot changed since the shards ran, or the plan "
                        "was edited; rerun the shards");
    }
  }
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const verify::Plan& own = plans[k];
    const std::string shard = "shard " + std::to_string(own.shard) + "/" +
                              std::to_string(own.shards) + " (" +
                              (dirs[k] / "trials.jsonl").string() + ")";
    const std::string option = verify::differingOption(own, first);
    const std::string cause =
        !option.empty() ? "the shards were run with different " + option + " (" +
                              verify::planDifference(own, first) + ")"
        : own.digest != first.digest ? "the shards' plans differ (digest " + own.digest + " in " +
                                           own.where + ", " + first.digest + " in " + first.where +
                                           ")"
                                     : "the row does not belong to its run's plan";
    verify::Plan expected = first;
    expected.shard = own.shard;
    expected.shards = own.shards;
    auto part = readTrials(dirs[k]);
    for (const TrialRow& r : part) {
      const std::string m = verify::planMismatch(r, expected);
      if (!m.empty()) {
        const std::size_t colon = r.where.rfind(':');
        throw ReportError(shard + " row " + r.where.substr(colon + 1) + ": " + m + " — " + cause);
      }
    }
    if (own.digest != first.digest)
      throw ReportError(shard + ": plan " + own.digest + " (" + own.where + "), but " +
                        first.where + " is plan " + first.digest + " — " + cause);
    provenance += " " + dirs[k].string() + " (" + std::to_string(part.size()) + " rows)";
    rows.insert(rows.end(), std::make_move_iterator(part.begin()),
                std::make_move_iterator(part.end()));
  }
  if (rows.empty()) throw ReportError("merge: no rows in any shard directory");
  for (std::string& w : checkSameRun(rows, merge_options)) result.warnings.push_back(std::move(w));
  checkNoDuplicateJobs(rows);
  checkNoMissingJobs(rows);
  sortByJob(rows);
  io::ensureWritableDirectory(out_dir);
  const io::DirectoryLock lock(out_dir, "walker verify merge");
  writeTrialsJsonl(rows, out_dir / "trials.jsonl");
  {
    verify::Plan merged = first;  // the whole run's: shard 0/1
    merged.shard = 0;
    merged.shards = 1;
    try {
      verify::writePlan(merged, out_dir / "plan.json");
    } catch (const io::WriteError& e) {
      throw ReportError(e.what());
    }
  }
  notes.push_back(provenance + ".");
  notes.insert(notes.end(), result.warnings.begin(), result.warnings.end());
  result.rows = rows.size();
  result.summary = writeSummaryAndReport(rows, out_dir, report_options, notes);
  return result;
}

}  // namespace walker::report
