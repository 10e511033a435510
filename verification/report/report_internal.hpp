// What the files of the report (report.hpp) share; not installed, not an API.
//
// The report is one job a file:
//   report_merge.cpp            checking that rows form one run, duplicate and missing
//                               jobs, order
//   report_summary.cpp          summary.json (groups, studies, experiments, gating
//                               failures, the headline) from the rows
//   report_maps.cpp             summary.json's stability maps
//   report_diagnosis.cpp        what explains a result: what each law claims, the accuracy
//                               hint, a convergence study's trend
//   report_terminal.cpp         the terminal summary table
//   report_markdown.cpp         report.md from a summary: its reading sections (header,
//                               terms, the paper's claims, checks, experiments, linear
//                               stability)
//   report_markdown_tables.cpp  report.md's result tables (gating, summary, GAS, errors,
//                               what explains a failure, studies, timing)
//   report_markdown_text.cpp    report.md's text: numbers, cells, escaping, table rows
//   report_robustness.cpp       the section "Robustness" from the rows
//   report_plots.cpp            OUT/plots/: gnuplot data and scripts, run through
//                               io/gnuplot.hpp
//   report.cpp                  writing the files: writeReport, mergeShards, trials.jsonl
// Rows are read and written by trial_row.hpp alone.
#pragma once

#include <filesystem>
#include <optional>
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
/// (report_diagnosis.cpp).
ClaimTerms claimTerms(const std::string& law);

/// A JSON number as a double; anything else (null) is NaN (report_summary.cpp).
double jsonNumber(const Json& v);

/// NaN and infinities as JSON null (report_summary.cpp).
Json number(double v);
Json number(const std::optional<double>& v);

/// A linearization's record (verify::LinearRecord) as summary.json writes it
/// (report_summary.cpp).
Json linearJson(const verify::LinearRecord& l);

/// summary.json's "maps": per law, its points and the trials that observed GAS at their
/// gains (report_maps.cpp).
Json mapsSummary(const std::vector<TrialRow>& rows);

/// report.md's section "Robustness" from the rows (report_robustness.cpp).
std::string robustnessSection(const std::vector<TrialRow>& rows);
/// report.md's section "Worst cases found": the suite's falsification searches (report_robustness.cpp).
std::string falsifySection(const std::vector<TrialRow>& rows);

// report.md's text (report_markdown_text.cpp): numbers with their units, a configuration,
// cells shared by the sections, Markdown escaping and table rows.

inline constexpr const char* kPi = "\xCE\xA0";          // Π
inline constexpr const char* kEps = "\xCE\xB5";         // ε
inline constexpr const char* kUplus = "U\xE2\x81\xBA";  // U⁺
inline constexpr const char* kCross = "\xE2\x9C\x97";   // ✗

/// Three significant digits; "n/a" for null/NaN.
std::string fmt(double v);
std::string fmt(const Json& v);
std::string joules(const Json& v);
/// Control rates in full: "16000", not "1.6e+04".
std::string hertz(const Json& v);
std::string percent(const Json& fraction);
/// A JSON value as words: a string without its quotes.
std::string plain(const Json& v);
std::string seedText(const Json& id);
/// Whether rows of the summary differ in integrator or accuracy (then the configuration
/// text names them).
bool mixedIntegration(const Json& summary);
/// "continuous, regularized, ε = 0.01" or "sampled 4000 Hz, paper, ε = 0.01", with
/// ", rk-merson 1e-06" appended when `with_integrator`.
std::string configurationText(const Json& g, bool with_integrator = false);
std::string gasCell(const Json& gas);
/// Text from rows and suite files, as Markdown shows it: no table syntax, no line break,
/// no HTML.
std::string text(const std::string& c);
/// Text for inside a code span: no backtick to close it, no line break.
std::string code(const std::string& c);
/// Markdown table row; every cell through text() (an error reason may hold anything).
std::string tableRow(const std::vector<std::string>& cells);
std::string tableRule(std::size_t n);

// report.md's result tables (report_markdown_tables.cpp), each a section of renderReport.
std::string gatingSection(const Json& s);
std::string summarySection(const Json& s);
std::string gasSection(const Json& s);
std::string errorSection(const Json& s);
std::string explanationSection(const Json& s);
std::string studiesSection(const Json& s, const PlotOutcome& plots);
std::string timingSection(const std::vector<TrialRow>& rows);

/// Writes `file` atomically (io/files.hpp); a failure is a ReportError naming the file
/// (report.cpp).
void writeFile(const std::filesystem::path& file, const std::string& text);

}  // namespace walker::report::detail
