// report.md's result tables (report.hpp, "Report and plots"; report_internal.hpp): the
// gating failures, the summary per law, GAS, errored trials, failed literal claims and what
// explains them, the convergence studies with their plots, timing; and their cells.
#include <walker/verification/report/report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <walker/verification/checks/checks.hpp>
#include <walker/verification/report/report_internal.hpp>

namespace walker::report {

// The text helpers and the sections report.md's files share (report_internal.hpp).
using namespace detail;

namespace {

/// "3/3", or "2/3 ✗ (worst margin -0.41, seed S)"; "–" when the check did not run.
std::string checkCell(const Json& checks, const std::string& name) {
  if (!checks.contains(name)) return "–";
  const Json& c = checks[name];
  std::string s = c["passed"].dump() + "/" + c["run"].dump();
  if (c["failed"].get<std::size_t>() > 0)
    s += std::string(" ") + kCross + " (worst margin " + fmt(c["worst_margin"]) + ", seed " +
         seedText(c["worst"]) + ")";
  return s;
}

std::string accountedName(const Json& checks) {
  return checks.contains("passivity_accounted") ? "passivity_accounted" : "lyapunov_accounted";
}

std::string literalCell(const Json& lit) {
  if (lit["run"].get<std::size_t>() == 0) return "–";
  return lit["held"].dump() + "/" + lit["run"].dump() + " (" + percent(lit["held_fraction"]) + ")";
}

std::string vRatioCell(const Json& w) {
  return w.is_null() ? "n/a" : fmt(w["value"]) + " (seed " + plain(w["seed"]) + ")";
}

/// "literal claim (30)" or "literal claim" for an unknown law.
std::string literalName(const Json& lit) {
  const int eq = lit["equation"].get<int>();
  return eq ? "literal claim (" + std::to_string(eq) + ")" : std::string("literal claim");
}

/// A term of a literal failure, with its value, in words; `w` is the worst trial's entry
/// (for Π from ε / sampling, its split by cause says which of the two, when it has one).
std::string termWords(const std::string& name, const Json& w) {
  const Json& value = w[name];
  if (name == "W_rot") return "W_rot = " + joules(value) + " (base-rotation residual)";
  if (name == "U_plus")
    return std::string(kUplus) + " = " + joules(value) +
           " (energy the stiffness modulation could not pay for)";
  if (name == "Pi_flight")
    return std::string(kPi) + " while the walker fell/was airborne = " + joules(value);
  if (name == "Pi_partial")
    return std::string(kPi) + " while only some feet touched the ground = " + joules(value);
  if (name == "Pi_budget") return std::string(kPi) + " from the PSS budget = " + joules(value);
  std::string s = std::string(kPi) + " from " + kEps + " / sampling = " + joules(value);
  if (w.contains("Pi_eps") && w.contains("Pi_hold"))
    s += std::abs(jsonNumber(w["Pi_hold"])) > std::abs(jsonNumber(w["Pi_eps"]))
             ? " (mostly sampling: the zero-order hold)"
             : " (mostly " + std::string(kEps) + ")";
  return s;
}

/// "Π = 0.1 J (airborne 0 J, PSS budget 0 J, ε / sampling 0.1 J)", with the split by
/// cause when the row has it.
std::string piSplitWords(const Json& w) {
  std::string s = std::string(kPi) + " = " + joules(w["Pi"]) + " (airborne " +
                  joules(w["Pi_flight"]) + ", partial support " + joules(w["Pi_partial"]) +
                  ", PSS budget " + joules(w["Pi_budget"]) + ", " + kEps +
                  " / sampling " + joules(w["Pi_rest"]);
  if (w.contains("Pi_eps") && w.contains("Pi_hold"))
    s += "; by cause: " + std::string(kEps) + " " + joules(w["Pi_eps"]) + ", budget " +
         joules(w["Pi_budget"]) + ", hold " + joules(w["Pi_hold"]);
  return s + ")";
}

/// The explanation line of one group whose literal claim failed.
std::string explanationLine(const Json& g, bool with_integrator) {
  const Json& lit = g["literal"];
  const Json& w = lit["worst"];
  const std::size_t failed = lit["run"].get<std::size_t>() - lit["held"].get<std::size_t>();
  std::string s = "- **" + text(g["law"].get<std::string>()) + "** (" +
                  text(configurationText(g, with_integrator)) + "; " +
                  text(g["family"].get<std::string>()) + "): " + literalName(lit);
  if (!lit["claim"].get<std::string>().empty())
    s += " `" + code(lit["claim"].get<std::string>()) + "`";
  s += " failed in " + std::to_string(failed) + "/" + lit["run"].dump() + " trials; worst trial " +
       w["trial"].dump() + " (seed " + plain(w["seed"]) + ", job " + w["job"].dump() +
       "): deficit " + joules(w["deficit"]) + ", ";
  const std::string dominant =
      w["explained_by"].is_null() ? "" : w["explained_by"].get<std::string>();
  if (dominant.empty())
    s += "which no ledger term explains (none is positive: check the accounted claim)";
  else
    s += "explained by " + termWords(dominant, w);
  s += "; " + piSplitWords(w);
  for (const auto& t : w["terms"]) {
    const std::string name = t.get<std::string>();
    if ((name == "W_rot" || name == "U_plus") && name != dominant)
      s += ", " + (name == "W_rot" ? std::string("W_rot") : std::string(kUplus)) + " = " +
           joules(w[name]);
  }
  s += "; the candidate terms sum to " + joules(w["terms_sum"]);
  if (w["flight"].get<bool>()) s += "; the walker was airborne";
  return s + ".\n";
}

std::string studyTable(const Json& study) {
  const bool eps = study["study"] == "eps";
  const char* setting = eps ? "eps" : "rate_hz";
  std::ostringstream md;
  md << "### " << study["law"].get<std::string>() << ": "
     << (eps ? std::string(kEps) : "control-rate") << " study (" << study["mode"].get<std::string>()
     << ", " << study["pss"].get<std::string>();
  if (eps && study["rate_hz"].is_number()) md << ", " << hertz(study["rate_hz"]) << " Hz";
  if (!eps && study["eps"].is_number()) md << ", " << kEps << " = " << fmt(study["eps"]);
  md << ", " << study["family"].get<std::string>() << ")\n\n"
     << tableRow({eps ? std::string(kEps) + " [rad/s]" : "rate [Hz]", "trials", "errors",
                  "mean literal deficit [J]", std::string("mean ") + kPi + " [J]",
                  "mean W_rot [J]"})
     << tableRule(6);
  for (const auto& p : study["points"])
    md << tableRow({eps ? fmt(p[setting]) : hertz(p[setting]), p["trials"].dump(),
                    p["errors"].dump(), fmt(p["mean_literal_deficit"]), fmt(p["mean_Pi"]),
                    fmt(p["mean_W_rot"])});
  md << "\nAs " << (eps ? std::string(kEps) + " falls" : std::string("the rate rises"))
     << ", the literal deficit " << study["trend"]["words"].get<std::string>() << ".\n\n";
  return md.str();
}

}  // namespace

/// GAS, observed: per Lyapunov law and family, convergence and the causes of the rest.
std::string detail::gasSection(const Json& s) {
  std::ostringstream md;
  bool any = false;
  for (const Json& g : s["groups"]) {
    const Json& gas = g["gas"];
    if (!gas.is_object() || gas["run"].get<int>() == 0) continue;
    if (!any) {
      md << "## GAS, observed\n\n"
         << tableRow({"law", "configuration", "family", "converged", "at rest", "median time",
                      "median decay rate of V", "why not (trials)"})
         << tableRule(8);
      any = true;
    }
    std::string causes;
    for (const auto& [k, n] : gas["causes"].items())
      causes += (causes.empty() ? "" : "; ") + k + " (" + n.dump() + ")";
    md << tableRow({g["law"].get<std::string>(), configurationText(g, mixedIntegration(s)),
                    g["family"].get<std::string>(),
                    gas["converged"].dump() + "/" + gas["run"].dump(),
                    gas["at_rest"].dump() + "/" + gas["run"].dump(),
                    gas["median_time"].is_number() ? fmt(gas["median_time"]) + " s" : "-",
                    gas["median_decay_rate"].is_number() ? fmt(gas["median_decay_rate"]) + " /s"
                                                         : "-",
                    causes.empty() ? "-" : causes});
  }
  if (any)
    md << "\nEvery non-converged trial's cause is in its row (`gas.cause`) and in the JUnit "
          "output; rerun one with `walker verify --job N` to look at its trajectory.\n\n";
  return md.str();
}

std::string detail::gatingSection(const Json& s) {
  const Json& failures = s["gating_failures"];
  if (failures.empty()) return "";
  std::ostringstream md;
  md << "## Gating failures\n\n"
     << tableRow({"job", "study", "law", "configuration", "family", "trial", "seed", "check",
                  "margin or reason"})
     << tableRule(9);
  std::size_t shown = 0;
  for (const auto& f : failures) {
    if (++shown > 50) break;
    const bool error = f["check"].is_null();
    md << tableRow({f["job"].dump(), f["study"].get<std::string>(), f["law"].get<std::string>(),
                    configurationText(f, mixedIntegration(s)), f["family"].get<std::string>(),
                    f["trial"].dump(), plain(f["seed"]),
                    error ? "(error)" : f["check"].get<std::string>(),
                    error ? f["error"].get<std::string>() : fmt(f["margin"])});
  }
  if (failures.size() > 50)
    md << "\n... and " << failures.size() - 50 << " more (see summary.json).\n";
  md << "\nMargins are in units of the tolerance: (tol - violation)/tol.\n\n";
  // What the numbers of the energy balances suggest (report::accuracyHint).
  std::set<std::string> hints;
  for (const auto& f : failures)
    if (f.contains("hint")) hints.insert(f["hint"].get<std::string>());
  for (const std::string& h : hints) md << "- " << text(h) << "\n";
  if (!hints.empty()) md << "\n";
  return md.str();
}

std::string detail::summarySection(const Json& s) {
  std::ostringstream md;
  md << "## Summary per law\n\nMain trials. Cells give passed/run; " << kCross
     << " marks a failure, with the worst margin (in units of the tolerance) and that trial's "
        "seed. Physics, closure and the accounted claim gate; the literal claim and GAS are "
        "findings unless the suite gates them.\n\n"
     << tableRow({"law", "configuration", "family", "trials", "errors", "physics", "closure",
                  "accounted claim", "literal claim held", "GAS converged", "worst V(T)/V(0)"})
     << tableRule(11);
  for (const auto& g : s["groups"]) {
    const Json& c = g["checks"];
    md << tableRow({g["law"].get<std::string>(), configurationText(g, mixedIntegration(s)),
                    g["family"].get<std::string>(), g["trials"].dump(),
                    std::to_string(g["errors"].size()), checkCell(c, "physics"),
                    checkCell(c, "closure"), checkCell(c, accountedName(c)),
                    literalCell(g["literal"]), gasCell(g["gas"]), vRatioCell(g["worst_V_ratio"])});
  }
  if (s["groups"].empty()) md << "\n(no main trials)\n";
  return md.str() + "\n";
}

std::string detail::errorSection(const Json& s) {
  std::ostringstream md;
  std::size_t n = 0;
  for (const auto& f : s["gating_failures"])
    if (f["check"].is_null()) {
      if (n++ == 0)
        md << "## Errored trials\n\n"
           << tableRow(
                  {"job", "study", "law", "configuration", "family", "trial", "seed", "reason"})
           << tableRule(8);
      md << tableRow({f["job"].dump(), f["study"].get<std::string>(), f["law"].get<std::string>(),
                      configurationText(f, mixedIntegration(s)), f["family"].get<std::string>(),
                      f["trial"].dump(), plain(f["seed"]), f["error"].get<std::string>()});
    }
  return n ? md.str() + "\n" : "";
}

std::string detail::explanationSection(const Json& s) {
  std::ostringstream md;
  md << "## Literal claims that failed, and the ledger term that explains them\n\n"
     << "Terms at the end of the worst trial (the failed one with the largest literal deficit): "
     << kPi << " split into " << kPi << " while the walker fell/was airborne, " << kPi
     << " from the PSS budget and " << kPi << " from " << kEps
     << " / sampling (the rest); W_rot, the base-rotation residual, and " << kUplus
     << ", (36)'s unpaid energy, where the law's claim involves them. The deficit is a maximum "
        "over time, the terms are end values: their sum bounds it only roughly.\n\n";
  std::size_t n = 0;
  for (const auto& g : s["groups"]) {
    const Json& lit = g["literal"];
    if (lit["run"].get<std::size_t>() == lit["held"].get<std::size_t>()) continue;
    md << explanationLine(g, mixedIntegration(s));
    ++n;
  }
  if (n == 0) md << "Every literal claim held in every main trial.\n";
  return md.str() + "\n";
}

std::string detail::studiesSection(const Json& s, const PlotOutcome& plots) {
  if (s["studies"].empty()) return "";
  std::ostringstream md;
  md << "## Convergence studies\n\nThe literal claim's deficit as " << kEps
     << " falls (continuous mode) and as the control rate rises (sampled mode), means over the "
        "trials of each setting. \"Tends to zero\": it never rises toward the fine end and ends "
        "below 10 % of its coarsest value.\n\n";
  std::vector<std::string> laws;
  for (const auto& st : s["studies"]) {
    const std::string law = st["law"].get<std::string>();
    if (std::find(laws.begin(), laws.end(), law) == laws.end()) laws.push_back(law);
  }
  for (const auto& law : laws) {
    for (const auto& st : s["studies"])
      if (st["law"] == law) md << studyTable(st);
    const auto png = plots.png_by_law.find(law);
    if (png != plots.png_by_law.end()) md << "![" << law << "](" << png->second << ")\n\n";
  }
  if (!plots.requested) md << "Plots were not requested.\n\n";
  for (const auto& p : plots.problems) md << "Plots: " << p << ".\n\n";
  return md.str();
}

std::string detail::timingSection(const std::vector<TrialRow>& rows) {
  double wall = 0, simulated = 0;
  const TrialRow* slowest = nullptr;
  for (const auto& r : rows) {
    if (std::isfinite(r.wall_seconds)) wall += r.wall_seconds;
    if (std::isfinite(r.t_end)) simulated += r.t_end;
    if (std::isfinite(r.wall_seconds) && (!slowest || r.wall_seconds > slowest->wall_seconds))
      slowest = &r;
  }
  if (!slowest) return "";
  std::ostringstream md;
  md << "## Timing\n\nWall time summed over trials: " << fmt(wall) << " s for " << fmt(simulated)
     << " simulated s (" << fmt(wall > 0 ? simulated / wall : kNaN)
     << " simulated s per wall s). Slowest trial: job " << slowest->job << " (" << slowest->law
     << ", " << enumToString(slowest->mode) << ", seed " << slowest->seed << "), " << fmt(slowest->wall_seconds)
     << " s.\n";
  return md.str();
}

}  // namespace walker::report
