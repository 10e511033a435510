// report.md (report.hpp, "Report and plots"): the Markdown text of a summary, section by
// section (header and verdict, terms, the paper's claims, gating failures, the summary
// per law, the checks, GAS, errored trials, failed literal claims and what explains them,
// convergence studies with their plots, timing).  The result tables are
// report_markdown_tables.cpp's, the helpers that format the text report_markdown_text.cpp's.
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
