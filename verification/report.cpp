// Writing the report's files (report.hpp): writeReport (summary.json, report.md and
// plots/ of one run), mergeShards (the same for shards read and merged, and their
// trials.jsonl) and writeTrialsJsonl.  The other jobs are in report_*.cpp
// (report_internal.hpp lists them).
#include <walker/verification/report.hpp>

#include <iterator>

#include <walker/io/files.hpp>
#include <walker/verification/report_internal.hpp>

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
  for (const auto& d : dirs) {
    auto part = readTrials(d);
    provenance += " " + d.string() + " (" + std::to_string(part.size()) + " rows)";
    rows.insert(rows.end(), std::make_move_iterator(part.begin()),
                std::make_move_iterator(part.end()));
  }
  if (rows.empty()) throw ReportError("merge: no rows in any shard directory");
  MergeResult result;
  result.warnings = checkSameRun(rows, merge_options);
  checkNoDuplicateJobs(rows);
  checkNoMissingJobs(rows);
  sortByJob(rows);
  io::ensureWritableDirectory(out_dir);
  const io::DirectoryLock lock(out_dir, "walker verify merge");
  writeTrialsJsonl(rows, out_dir / "trials.jsonl");
  notes.push_back(provenance + ".");
  notes.insert(notes.end(), result.warnings.begin(), result.warnings.end());
  result.rows = rows.size();
  result.summary = writeSummaryAndReport(rows, out_dir, report_options, notes);
  return result;
}

}  // namespace walker::report
