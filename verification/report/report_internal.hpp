// What the files of the report (report.hpp) share; not installed, not an API.
//
// The report is one job a file:
//   report_merge.cpp     checking that rows form one run, duplicate and missing jobs, order
//   report_summary.cpp   summary.json (groups, studies, the headline) from the rows, what
//                        each law claims, and the terminal summary table
//   report_markdown.cpp  report.md from a summary
//   report_robustness.cpp  the section "Robustness" from the rows
//   report_plots.cpp     OUT/plots/: gnuplot data and scripts, run through io/gnuplot.hpp
//   report.cpp           writing the files: writeReport, mergeShards, trials.jsonl
// Rows are read and written by trial_row.hpp alone.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <walker/verification/report/report.hpp>

namespace walker::report::detail {

/// What a law claims (controller/laws.hpp), for naming the terms that explain a failure
/// of its literal claim (report_summary.cpp).
struct ClaimTerms {
  int equation = 0;  ///< the paper's inequality, 0 if unknown
  std::string literal, accounted;
  bool W_rot = true;   ///< W_rot enters the literal claim's deficit
  bool U_plus = true;  ///< U⁺ enters it
};

/// The claim of the law named `law`; an unknown law id gets every term as a candidate
/// (report_summary.cpp).
ClaimTerms claimTerms(const std::string& law);

/// A JSON number as a double; anything else (null) is NaN (report_summary.cpp).
double jsonNumber(const Json& v);

/// report.md's section "Robustness" from the rows (report_robustness.cpp).
std::string robustnessSection(const std::vector<TrialRow>& rows);
/// report.md's section "Worst cases found": the suite's falsification searches (report_robustness.cpp).
std::string falsifySection(const std::vector<TrialRow>& rows);

/// Writes `file` atomically (io/files.hpp); a failure is a ReportError naming the file
/// (report.cpp).
void writeFile(const std::filesystem::path& file, const std::string& text);

}  // namespace walker::report::detail
