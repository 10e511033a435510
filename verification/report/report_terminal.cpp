// The summary as a table on a terminal (report.hpp printSummaryTable): a row per
// configuration, a column per check of the check table that names one.
#include <walker/verification/report/report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include <walker/verification/checks/checks.hpp>
#include <walker/verification/report/report_internal.hpp>

namespace walker::report {

using detail::jsonNumber;

void printSummaryTable(const Json& summary, std::ostream& out) {
  // Columns: the check table's (checks.hpp CheckColumn: short names, one letter each would
  // be cryptic); the checks that share a header share a column.
  struct Column {
    std::string header;
    int width;
    std::vector<std::string> checks;
  };
  std::vector<Column> cols;
  for (const verify::CheckInfo& k : verify::checkTable()) {
    if (!k.column.header) continue;
    auto same = std::find_if(cols.begin(), cols.end(),
                             [&](const Column& c) { return c.header == k.column.header; });
    if (same == cols.end()) same = cols.insert(cols.end(), Column{k.column.header, k.column.width, {}});
    same->checks.push_back(k.name);
  }
  char line[512];
  // The family column is as wide as the longest family name ("stance-20s", "basin-0.05").
  int fw = 6;
  for (const auto& g : summary.value("groups", Json::array()))
    fw = std::max(fw, static_cast<int>(g.value("family", "").size()));
  std::snprintf(line, sizeof line, "law   configuration              %-*s  trials errors", fw,
                "family");
  std::string head = line;
  for (const auto& c : cols) {
    std::snprintf(line, sizeof line, " %*s", c.width, c.header.c_str());
    head += line;
  }
  out << head << "\n";
  for (const auto& g : summary.value("groups", Json::array())) {
    const Json checks = g.value("checks", Json::object());
    // A column's cell: passed/run of the first of its checks that ran in the group.
    auto frac = [&](const Column& col) -> std::string {
      for (const std::string& check : col.checks)
        if (checks.contains(check))
          return std::to_string(checks[check].value("passed", 0)) + "/" +
                 std::to_string(checks[check].value("run", 0));
      return "-";
    };
    // A short label: mode and rate, PSS form; realistic: GAF source and torque scale.
    std::string config = g.value("mode", "") == "sampled"
                             ? std::to_string(static_cast<int>(jsonNumber(g["rate_hz"]))) + " Hz"
                             : "continuous";
    config += " " + g.value("pss", "").substr(0, 3);
    if (g.value("tier", "ideal") == "realistic") {
      char t[64];
      std::snprintf(t, sizeof t, " %s x%g", g.value("gaf", "").c_str(),
                    jsonNumber(g.value("torque_scale", Json(1.0))));
      config += t;
    }
    std::snprintf(line, sizeof line, "%-5s %-26s %-*s %7d %6zu", g.value("law", "").c_str(),
                  config.c_str(), fw, g.value("family", "").c_str(), g.value("trials", 0),
                  g.value("errors", Json::array()).size());
    std::string row = line;
    for (const auto& c : cols) {
      std::snprintf(line, sizeof line, " %*s", c.width, frac(c).c_str());
      row += line;
    }
    out << row << "\n";
  }
  const Json exps = summary.value("experiments", Json::array());
  if (!exps.empty()) {
    int ew = 10;
    for (const auto& e : exps) ew = std::max(ew, static_cast<int>(e.value("experiment", "").size()));
    std::snprintf(line, sizeof line, "\n%-*s law   mechanics        claim   trials held  expect  met  what follows\n",
                  ew, "experiment");
    out << line;
    for (const auto& e : exps) {
      const std::string expect = e.value("expect", "none");
      const std::string met = expect == "none" ? "-"
                                               : std::to_string(e.value("expectation_met", 0)) + "/" +
                                                     std::to_string(e.value("expectation_run", 0));
      std::snprintf(line, sizeof line, "%-*s %-5s %-16s %-7s %6d %2d/%-2d %-6s %5s  ", ew,
                    e.value("experiment", "").c_str(), e.value("law", "").c_str(),
                    e.value("mechanics", "").c_str(), e.value("finding", "").c_str(),
                    e.value("trials", 0), e.value("claim_held", 0), e.value("claim_run", 0),
                    expect.c_str(), met.c_str());
      out << line << (e["conclusion"].is_string() ? e["conclusion"].get<std::string>() : "") << "\n";
    }
  }
  const Json studies = summary.value("studies", Json::array());
  if (!studies.empty()) {
    out << "\nconvergence study  law   setting        trials errors gating-failed literal-held\n";
    for (const auto& st : studies) {
      const bool eps = st.value("study", "") == "eps";
      for (const auto& p : st.value("points", Json::array())) {
        char setting[64];
        if (eps)
          std::snprintf(setting, sizeof setting, "eps %g", jsonNumber(p["eps"]));
        else
          std::snprintf(setting, sizeof setting, "%g Hz", jsonNumber(p["rate_hz"]));
        std::snprintf(line, sizeof line, "%-18s %-5s %-14s %6d %6d %13d %6d/%-5d\n",
                      eps ? "eps (continuous)" : "rate (sampled)", st.value("law", "").c_str(),
                      setting, p.value("trials", 0), p.value("errors", 0),
                      p.value("gating_failed", 0), p.value("literal_held", 0),
                      p.value("literal_run", 0));
        out << line;
      }
    }
  }
  const Json failures = summary.value("gating_failures", Json::array());
  if (!failures.empty()) {
    out << "\nfailing rows (" << failures.size() << "):\n";
    for (const auto& f : failures) {
      const bool error = f["check"].is_null();
      out << "  job " << f.value("job", 0L) << " " << f.value("study", "") << " "
          << f.value("law", "") << " " << f.value("family", "") << " trial "
          << f.value("trial", 0L) << " seed " << f.value("seed", "") << ": ";
      if (error) {
        out << "ERROR " << f.value("error", "") << "\n";
        continue;
      }
      char m[64];
      std::snprintf(m, sizeof m, "%.3g", jsonNumber(f["margin"]));
      out << f.value("check", "") << " margin " << m;
      if (f.contains("hint")) out << ": " << f["hint"].get<std::string>();
      out << "\n";
    }
  }
  if (summary.contains("gains_all")) {
    const bool mixed = summary.value("gains", Json()) == "mixed";
    if (mixed) out << "gains (mixed: a configuration's kp/kd replaces K_P/K_D):\n";
    for (const auto& g : summary["gains_all"])
      if (g.is_string() && !g.get<std::string>().empty())
        out << (mixed ? "  " : "gains: ") << g.get<std::string>() << "\n";
  }
  out << (summary.value("gating_passed", false) ? "All gating checks passed.\n"
                                                : "GATING FAILURES: see report.md.\n");
}

}  // namespace walker::report
