// report.md (report.hpp, "Report and plots"): the Markdown text of a summary, section by
// section (header and verdict, terms, the paper's claims, gating failures, the summary
// per law, the checks, GAS, errored trials, failed literal claims and what explains them,
// convergence studies with their plots, timing) and the helpers that format its cells.
#include <walker/verification/report/report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include <walker/verification/checks/checks.hpp>
#include <walker/verification/report/report_internal.hpp>

namespace walker::report {

using detail::claimTerms;
using detail::jsonNumber;

// =========================================================================================
// Text helpers

namespace {

const char* kPi = "\xCE\xA0";          // Π
const char* kEps = "\xCE\xB5";         // ε
const char* kUplus = "U\xE2\x81\xBA";  // U⁺
const char* kCross = "\xE2\x9C\x97";   // ✗

/// Three significant digits; "n/a" for null/NaN.
std::string fmt(double v) {
  if (std::isnan(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
std::string fmt(const Json& v) {
  if (v.is_number_integer()) return v.dump();
  return fmt(jsonNumber(v));
}
std::string joules(const Json& v) { return fmt(v) + " J"; }
/// Control rates in full: "16000", not "1.6e+04".
std::string hertz(const Json& v) {
  const double x = jsonNumber(v);
  if (std::isnan(x)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}
std::string percent(const Json& fraction) {
  return fraction.is_number() ? fmt(100.0 * fraction.get<double>()) + " %" : "n/a";
}
/// A JSON value as words: a string without its quotes.
std::string plain(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }
std::string seedText(const Json& id) { return id.is_null() ? "n/a" : plain(id["seed"]); }

/// Whether rows of the summary differ in integrator or accuracy (then the configuration
/// text names them).
bool mixedIntegration(const Json& summary) {
  return summary["integrator"] == "mixed" || summary["accuracy"] == "mixed";
}

/// "continuous, regularized, ε = 0.01" or "sampled 4000 Hz, paper, ε = 0.01", with
/// ", rk-merson 1e-06" appended when `with_integrator`.
std::string configurationText(const Json& g, bool with_integrator = false) {
  std::string s = g["mode"].get<std::string>();
  if (g.contains("rate_hz") && g["rate_hz"].is_number()) s += " " + hertz(g["rate_hz"]) + " Hz";
  s += ", " + g["pss"].get<std::string>();
  if (g.contains("eps") && g["eps"].is_number())
    s += ", " + std::string(kEps) + " = " + fmt(g["eps"]);
  if (with_integrator) s += ", " + g["integrator"].get<std::string>() + " " + fmt(g["accuracy"]);
  if (g.value("tier", std::string("ideal")) == "realistic")
    s += ", realistic: GAF " + g.value("gaf", std::string("?")) + ", torque limits x" +
         fmt(g.value("torque_scale", Json(1.0)));
  return s;
}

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

std::string gasCell(const Json& gas) {
  if (gas["run"].get<std::size_t>() == 0) return "–";
  std::string s = gas["converged"].dump() + "/" + gas["run"].dump() + " (" +
                  percent(gas["converged_fraction"]) + ")";
  if (gas["median_time"].is_number()) s += ", median " + fmt(gas["median_time"]) + " s";
  return s;
}

std::string vRatioCell(const Json& w) {
  return w.is_null() ? "n/a" : fmt(w["value"]) + " (seed " + plain(w["seed"]) + ")";
}

/// Text from rows and suite files, as Markdown shows it: no table syntax, no line break,
/// no HTML.
std::string text(const std::string& c) {
  std::string s;
  for (char ch : c)
    s += ch == '|'                  ? std::string("\\|")
         : ch == '\n' || ch == '\r' ? std::string(" ")
         : ch == '<'                ? std::string("&lt;")
         : ch == '>'                ? std::string("&gt;")
         : ch == '&'                ? std::string("&amp;")
                                    : std::string(1, ch);
  return s;
}

/// Text for inside a code span: no backtick to close it, no line break.
std::string code(const std::string& c) {
  std::string s;
  for (char ch : c) s += ch == '`' ? '\'' : ch == '\n' || ch == '\r' ? ' ' : ch;
  return s;
}

/// Markdown table row; every cell through text() (an error reason may hold anything).
std::string tableRow(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const auto& c : cells) s += " " + text(c) + " |";
  return s + "\n";
}
std::string tableRule(std::size_t n) {
  std::string s = "|";
  for (std::size_t i = 0; i < n; ++i) s += "---|";
  return s + "\n";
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

}  // namespace

// =========================================================================================
// report.md

namespace {

/// A uniform field's value, or its list when mixed ("cpodes", "cpodes, rk-merson").
std::string uniformText(const Json& s, const char* name, const char* plural) {
  const Json& values = s[name] == "mixed" ? s[plural] : Json::array({s[name]});
  std::string out;
  for (const auto& v : values)
    out += (out.empty() ? "" : ", ") + (v.is_string() ? v.get<std::string>() : fmt(v));
  return out.empty() ? "n/a" : out;
}

std::string headerSection(const Json& s, const std::vector<std::string>& notes) {
  std::ostringstream md;
  md << "# Verification report\n\n"
     << "Suite `" << (s["suite"].is_string() ? code(s["suite"].get<std::string>()) : "n/a")
     << "`, master seed " << text(plain(s["master_seed"])) << ", version "
     << text(uniformText(s, "version", "versions"));
  if (s["version"] == "mixed") md << " (**mixed versions**)";
  md << "; integrator " << text(uniformText(s, "integrator", "integrators")) << ", accuracy "
     << text(uniformText(s, "accuracy", "accuracies")) << ".\n\n";
  if (s.contains("gains_all") && !s["gains_all"].empty()) {
    md << (s["gains"] == "mixed" ? "Gains (mixed: the configurations set their own):\n\n"
                                 : "Gains:");
    for (const auto& g : s["gains_all"])
      md << (s["gains"] == "mixed" ? "- " : " ") << text(plain(g)) << (s["gains"] == "mixed" ? "\n" : ".\n");
    md << "\n";
  }
  if (s["complete"].get<bool>())
    md << "Rows: " << s["rows"].dump() << " of " << s["jobs_total"].dump()
       << " jobs (complete).\n\n";
  else
    md << "**PARTIAL**: " << s["rows"].dump() << " of " << s["jobs_total"].dump() << " jobs ("
       << s["missing_jobs"].dump()
       << " missing): a shard. The verdict below covers these rows only.\n\n";
  const std::size_t errors = s["errors"].get<std::size_t>();
  const std::size_t checks = s["gating_failures"].size() - errors;
  if (s["rows"].get<std::size_t>() == 0)
    md << "**Gating: FAILED**: there are no rows, so nothing was verified.\n\n";
  else if (s["gating_passed"].get<bool>())
    md << "**Gating: PASSED**: every gating check of every trial passed and no trial errored.\n\n";
  else
    md << "**Gating: FAILED**: " << checks << " gating check failure" << (checks == 1 ? "" : "s")
       << ", " << errors << " errored trial" << (errors == 1 ? "" : "s")
       << ". An errored main trial's checks could not be run, so it counts as a gating "
          "failure (a convergence-study run that could not finish is a finding, shown in "
          "its study's table).\n\n";
  for (const auto& n : notes) md << "> " << text(n) << "\n>\n";
  if (!notes.empty()) md << "\n";
  return md.str();
}

/// The terms the report uses, in one place (docs/theory.md derives them).
std::string glossarySection() {
  return "## Terms\n\n"
         "- **Q**, **V**: the storage (Lyapunov) function KE + ½ eᵀK_P e, e = q_d - q_j.\n"
         "- **W_c**, **W_rel**: work of the contact forces on the robot, all of it and relative to "
         "the centre of mass (CoM).\n"
         "- **W_rot**: the base-rotation residual, ∫ ω_b·Σ(p_i - p_c)×F_i: the contact moment's "
         "power that the paper's decoupled model (21) leaves out; it enters the literal claims "
         "(24), (26), (30), (37) in the full floating base.\n"
         "- **Π**: power the law asked for and did not get (q̇ᵀτ_applied - q̇ᵀτ_rest - σ), split "
         "by cause: **Π_eps** (the PSS inactive or regularised below ε), **Π_budget** (the PSS "
         "budget clamp), **Π_hold** (the zero-order hold between samples, and actuator limits); "
         "**Π_flight** is the part accrued while no foot touched the ground.\n"
         "- **U⁺**: law (36)'s withheld dissipation that no fall of κ paid for.\n"
         "- **Literal claim**: the paper's inequality as stated; **accounted claim**: the same "
         "with Π, W_rot and U⁺ joining the supply, implied by closure.\n"
         "- **Closure**: the law's own power balance, every joule explained (0 to tolerance).\n"
         "- **m g h**: the robot's potential energy standing (h: CoM height), the scale of the "
         "deficits; a run whose energy terms exceed 10 m g h **blew up**.\n"
         "- **Margin**: (tolerance - violation)/tolerance; a check passes iff margin >= 0.\n\n";
}

/// One cause of a literal deficit in words, with its value.
std::string causeWords(const std::string& name, const Json& value) {
  static const std::map<std::string, std::string> words = {
      {"Pi_hold", "\xCE\xA0_hold (the zero-order hold)"},
      {"Pi_eps", "\xCE\xA0_eps (PSS below \xCE\xB5: the CoM moves while the joints are still)"},
      {"Pi_budget", "\xCE\xA0_budget (the PSS budget)"},
      {"Pi_flight", "\xCE\xA0 while airborne"},
      {"Pi_partial", "\xCE\xA0 on partial support (some feet off the ground)"},
      {"W_rot", "W_rot (base rotation, missing from the decoupled model)"},
      {"U_plus", "U\xE2\x81\xBA (withheld dissipation κ did not pay)"}};
  return words.at(name) + " " + joules(value);
}

std::string percentOf(const Json& v, const Json& scale) {
  if (!v.is_number() || !scale.is_number() || scale.get<double>() <= 0) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, " (%.2g %%)", 100 * v.get<double>() / scale.get<double>());
  return buf;
}

/// report.md's first table: the paper's claims, where the suite's artifacts are removed,
/// and what breaks them at the default setting, in J and as a fraction of m g h.
std::string headlineSection(const Json& s) {
  const Json& rows = s["headline"];
  if (!rows.is_array() || rows.empty()) return "";
  std::ostringstream md;
  md << "## The paper's claims\n\n"
     << "Holds literally? is judged where the suite's own artifacts are removed: the finest "
        "setting of each convergence study (the highest control rate; continuous mode at the "
        "smallest " << kEps << "). What breaks it is measured at the default setting (the main "
        "stance trials): the mean literal deficit and the ledger terms that make it, in J and as "
        "a fraction of the robot's m g h.\n\n"
     << tableRow({"law", "paper's claim", "holds literally? (artifact-free)",
                  "deficit there", "what breaks it at the default setting",
                  "what decides the cause"})
     << tableRule(6);
  for (const Json& h : rows) {
    const Json& af = h["artifact_free"];
    const Json& scale = h["robot_energy"];
    std::string holds = "not studied";
    std::string there;
    if (af["run"].get<int>() > 0) {
      holds = std::string(af["held"] == af["run"] ? "**yes** " : "**no** ") +
              af["held"].dump() + "/" + af["run"].dump();
      for (const Json& w : af["settings"]) {
        there += (there.empty() ? "" : "; ") +
                 (w["study"] == "eps" ? std::string("continuous, ") + kEps + " = " + fmt(w["eps"])
                                      : hertz(w["rate_hz"]) + " " + w["pss"].get<std::string>()) +
                 ": " + joules(w["mean_literal_deficit"]) +
                 percentOf(w["mean_literal_deficit"], scale) + " (" + kPi + " " +
                 joules(w["mean_Pi"]) + (claimTerms(h["law"].get<std::string>()).W_rot
                                             ? ", W_rot " + joules(w["mean_W_rot"])
                                             : std::string()) + ")";
        if (w["blew_up"].get<int>() > 0) there += ", " + w["blew_up"].dump() + " blew up";
      }
    }
    const Json& d = h["default"];
    const Json& c = d["causes"];
    std::vector<std::pair<double, std::string>> terms;
    for (const char* k :
         {"Pi_hold", "Pi_eps", "Pi_budget", "Pi_flight", "Pi_partial", "W_rot", "U_plus"})
      if (c.contains(k) && c[k].is_number() && std::abs(c[k].get<double>()) > 1e-6)
        terms.emplace_back(c[k].get<double>(), causeWords(k, c[k]) + percentOf(c[k], scale));
    std::sort(terms.begin(), terms.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    std::string breaks = "deficit " + joules(c["deficit"]) + percentOf(c["deficit"], scale) +
                         " (held in " + percent(d["held_fraction"]) + ")";
    for (std::size_t i = 0; i < terms.size(); ++i) breaks += (i ? "; " : ": ") + terms[i].second;
    if (d["blew_up"].get<int>() > 0)
      breaks += "; " + d["blew_up"].dump() + " of its trials blew up (energy over 10 m g h)";
    // What decides the cause: the linearization at the default equilibrium and the
    // experiments on this law.  Without them the terms above are the ledger's, a hypothesis.
    std::string decided;
    const std::string law = h["law"].get<std::string>();
    if (d.contains("linear") && d["linear"].is_object() && d["linear"]["growth"].is_number())
      decided = "linearized at its equilibrium: " + plain(d["linear"]["verdict"]) + ", Re " +
                fmt(d["linear"]["growth"]) + " /s";
    for (const Json& e : s.value("experiments", Json::array()))
      if (e["law"] == law && e.value("expect", "none") == "none")
        decided += (decided.empty() ? "" : "; ") + e["experiment"].get<std::string>() + " (" +
                   e["claim_held"].dump() + "/" + e["claim_run"].dump() + " held): " +
                   plain(e["conclusion"]);
    if (decided.empty())
      decided = "hypothesis: no decisive experiment in this suite (the terms beside it are the "
                "ledger's, not a cause shown by switching one off)";
    md << tableRow({law,
                    (h["equation"].get<int>() ? "(" + h["equation"].dump() + ") " : std::string()) +
                        "`" + code(h["claim"].get<std::string>()) + "`",
                    holds,
                    there.empty() ? "-" : there, breaks, decided});
  }
  md << "\n";
  return md.str();
}

/// What each check catches, one line each (checks.hpp checkTable()).
std::string checksSection() {
  std::ostringstream md;
  md << "## The checks\n\nEach gating check exists to catch one kind of error:\n\n";
  for (const verify::CheckInfo& c : verify::checkTable())
    md << "- `" << c.name << "`: " << c.catches << ".\n";
  md << "\n";
  return md.str();
}

/// The configuration's referee keys, when it has any: the mechanics, the gains, the contact,
/// the variant ("fixed-base, K_D 0.5"); "" for the robot as built at the suite's gains.
std::string refereeText(const Json& g) {
  std::vector<std::string> parts;
  if (g.value("mechanics", "compliant") != "compliant") parts.push_back(g["mechanics"]);
  if (g.contains("kp") && g["kp"].is_number()) parts.push_back("K_P " + fmt(g["kp"]));
  if (g.contains("kd") && g["kd"].is_number()) parts.push_back("K_D " + fmt(g["kd"]));
  if (g.contains("stiffness_scale") && jsonNumber(g["stiffness_scale"]) != 1)
    parts.push_back("contact stiffness x" + fmt(g["stiffness_scale"]));
  if (g.contains("transition_velocity") && g["transition_velocity"].is_number())
    parts.push_back("transition velocity " + fmt(g["transition_velocity"]) + " m/s");
  if (g.value("variant", "none") != "none") parts.push_back("variant " + g["variant"].get<std::string>());
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : ", ") + p;
  return s;
}

/// Controls (experiments with an expectation, which gate) and decisive experiments (which
/// the headline cites): what each isolates, how it ran, what came out, what follows.
std::string experimentsSection(const Json& s) {
  const Json& exps = s.value("experiments", Json::array());
  if (exps.empty()) return "";
  std::ostringstream md;
  md << "## Controls and decisive experiments\n\n"
        "Each runs the suite's configuration with the keys named changed (docs/theory.md "
        "section 8). A **control** has an expectation that gates: a positive control is a "
        "configuration where the paper's assumptions hold, so a right law's claim must hold "
        "there; a negative control one where the finding must come out as a failure (a "
        "verifier that always said \"holds\" would fail it). A **decisive experiment** switches "
        "off, locks or sweeps one suspected cause of a failure; the conclusion that follows "
        "from its outcome is the suite's own words.\n\n";
  for (const bool controls : {true, false}) {
    bool any = false;
    for (const Json& e : exps) {
      if ((e.value("expect", "none") != "none") != controls) continue;
      if (!any) {
        md << (controls ? "### Controls\n\n" : "### Decisive experiments\n\n")
           << tableRow({"experiment", "law", "isolates", "how it ran", "claim", "held",
                        controls ? "expected: met" : "mean deficit", "GAS", "what follows"})
           << tableRule(9);
        any = true;
      }
      std::string how = refereeText(e);
      how += (how.empty() ? "" : "; ") + configurationText(e, true) + ", " +
             e["family"].get<std::string>() + " start " + e.value("start", "?");
      const std::string held = e["claim_held"].dump() + "/" + e["claim_run"].dump();
      const std::string third =
          controls ? e["expect"].get<std::string>() + ": " + e["expectation_met"].dump() + "/" +
                         e["expectation_run"].dump() +
                         (e["expectation_met"] == e["expectation_run"] ? "" : " " + std::string(kCross))
                   : joules(e["causes"]["deficit"]);
      md << tableRow({e["experiment"].get<std::string>(), e["law"].get<std::string>(),
                      plain(e["isolates"]), how, e["finding"].get<std::string>(), held, third,
                      gasCell(e["gas"]), plain(e["conclusion"])});
    }
    if (any) md << "\n";
  }
  return md.str();
}

/// The linearized closed loop at each stability law's equilibrium, and the maps.
std::string linearSection(const Json& s, const PlotOutcome& plots) {
  std::ostringstream md;
  bool any = false;
  auto header = [&] {
    if (any) return;
    md << "## Linear stability at the equilibrium\n\n"
          "The closed loop (continuous mode, contacts included) linearized at the law's static "
          "equilibrium for the configuration (docs/theory.md section 8.3). A positive real part "
          "is an exponentially growing motion: the equilibrium is not locally stable, so the law "
          "cannot be GAS there. Neutral modes (|Re| < 1e-3 /s: the standing robot's sliding, "
          "which Simbody's friction leaves undamped to first order) are left out.\n\n";
    any = true;
  };
  bool table = false;
  for (const std::string key : {"groups", "experiments"})
    for (const Json& g : s.value(key, Json::array())) {
      const Json& l = g.value("linear", Json());
      if (!l.is_object()) continue;
      header();
      if (!table) {
        md << tableRow({"law", "configuration", "family", "equilibrium", "largest Re", "frequency",
                        "moves most", "verdict"})
           << tableRule(8);
        table = true;
      }
      std::string config = refereeText(g);
      if (g.value("experiment", "") != "")
        config = "experiment " + g["experiment"].get<std::string>() + (config.empty() ? "" : ": " + config);
      md << tableRow({g["law"].get<std::string>(), config.empty() ? "the suite's run" : config,
                      g["family"].get<std::string>(), l["equilibrium"].get<bool>() ? "found" : "NOT found",
                      l["growth"].is_number() ? fmt(l["growth"]) + " /s" : "-",
                      l["frequency_hz"].is_number() ? fmt(l["frequency_hz"]) + " Hz" : "-",
                      plain(l["mode"]), plain(l["verdict"])});
    }
  if (table) md << "\n";
  for (const Json& m : s.value("maps", Json::array())) {
    header();
    const std::string law = m["law"].get<std::string>();
    md << "### Map: " << text(law) << "\n\n";
    const auto png = plots.png_by_law.find("map:" + law);
    if (png != plots.png_by_law.end()) md << "![" << law << " stability map](" << png->second << ")\n\n";
    std::vector<double> kds;
    for (const Json& p : m["points"])
      if (std::find(kds.begin(), kds.end(), jsonNumber(p["kd"])) == kds.end()) kds.push_back(jsonNumber(p["kd"]));
    std::vector<std::string> head{"K_P \\ K_D"};
    for (double kd : kds) head.push_back(fmt(kd));
    md << tableRow(head) << tableRule(head.size());
    std::vector<std::string> row;
    double kp = std::numeric_limits<double>::quiet_NaN();
    for (const Json& p : m["points"]) {
      if (jsonNumber(p["kp"]) != kp) {
        if (!row.empty()) md << tableRow(row);
        kp = jsonNumber(p["kp"]);
        row = {fmt(kp)};
      }
      row.push_back(p["equilibrium"].get<bool>() && p["growth"].is_number() ? fmt(p["growth"]) : "-");
    }
    if (!row.empty()) md << tableRow(row);
    md << "\nLargest non-neutral Re λ [1/s]; '-': no equilibrium with every foot loaded.";
    std::string obs;
    for (const Json& o : m["observed"])
      obs += (obs.empty() ? "" : "; ") + std::string("K_P ") + fmt(o["kp"]) + ", K_D " + fmt(o["kd"]) +
             ": " + o["converged"].dump() + "/" + o["run"].dump();
    if (!obs.empty()) md << " GAS observed in the suite's trials (converged/run): " << obs << ".";
    md << "\n\n";
  }
  return md.str();
}

/// GAS, observed: per Lyapunov law and family, convergence and the causes of the rest.
std::string gasSection(const Json& s) {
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

std::string gatingSection(const Json& s) {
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

std::string summarySection(const Json& s) {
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

std::string errorSection(const Json& s) {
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

std::string explanationSection(const Json& s) {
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

std::string studiesSection(const Json& s, const PlotOutcome& plots) {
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

std::string timingSection(const std::vector<TrialRow>& rows) {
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

}  // namespace

std::string renderReport(const Json& summary, const std::vector<TrialRow>& rows,
                         const PlotOutcome& plots, const std::vector<std::string>& notes) {
  return headerSection(summary, notes) + glossarySection() + headlineSection(summary) +
         gatingSection(summary) + summarySection(summary) + checksSection() + gasSection(summary) +
         experimentsSection(summary) + linearSection(summary, plots) + errorSection(summary) +
         explanationSection(summary) + detail::robustnessSection(rows) +
         detail::falsifySection(rows) +
         studiesSection(summary, plots) + timingSection(rows);
}

}  // namespace walker::report
