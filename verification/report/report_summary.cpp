// summary.json (report.hpp, "Summary"): the rows of one run grouped by configuration
// (main trials) and by convergence study, each check's counts and worst margin, the
// literal claims and the ledger terms that explain their failures, GAS, the experiments,
// the gating failures, the headline per law.  What each law claims and the accuracy hint
// are report_diagnosis.cpp's, the stability maps report_maps.cpp's, the terminal table
// report_terminal.cpp's.
#include <walker/verification/report/report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <utility>

#include <walker/controller/law_table.hpp>
#include <walker/controller/laws.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/oracle/paper_claims.hpp>
#include <walker/verification/report/report_internal.hpp>

namespace walker::report {

using detail::ClaimTerms;
using detail::claimTerms;
using detail::jsonNumber;
using detail::linearJson;
using detail::mapsSummary;
using detail::number;

double detail::jsonNumber(const Json& v) { return v.is_number() ? v.get<double>() : kNaN; }
Json detail::number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json detail::number(const std::optional<double>& v) { return v ? number(*v) : Json(nullptr); }

Json detail::linearJson(const verify::LinearRecord& l) {
  return Json{{"equilibrium", l.equilibrium}, {"growth", number(l.growth)},
              {"frequency_hz", number(l.frequency_hz)}, {"mode", l.mode}, {"verdict", l.verdict}};
}

namespace {

// =========================================================================================
// Summary helpers

/// Full-precision text of a number, for grouping keys.
std::string keyText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string keyText(const std::optional<double>& v) { return v ? keyText(*v) : "null"; }

/// Margin a is worse than margin b (NaN, a check that produced no number, is the worst).
bool worseMargin(double a, double b) {
  if (std::isnan(a)) return !std::isnan(b);
  return !std::isnan(b) && a < b;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double fraction(std::size_t part, std::size_t whole) {
  return whole ? static_cast<double>(part) / static_cast<double>(whole) : kNaN;
}

/// job, trial, seed of a row, for "worst" entries.
Json identify(const TrialRow& r) {
  return Json{{"job", r.job}, {"trial", r.trial}, {"seed", std::to_string(r.seed)}};
}

/// The checks of these rows, in the check table's order (checks.hpp checkTable()).
std::vector<verify::CheckId> checkIds(const std::vector<const TrialRow*>& rows) {
  std::vector<bool> seen(verify::checkTable().size(), false);
  for (const auto* r : rows)
    for (verify::CheckId id : r->checks.ids()) seen[verify::index(id)] = true;
  std::vector<verify::CheckId> out;
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (seen[i]) out.push_back(static_cast<verify::CheckId>(i));
  return out;
}

using Rows = std::vector<const TrialRow*>;

Json errorList(const Rows& rows) {
  Json out = Json::array();
  for (const auto* r : rows)
    if (!r->ok) {
      Json e = identify(*r);
      e["reason"] = r->error;
      out.push_back(e);
    }
  return out;
}

/// One check over the rows: run, passed, worst margin and its trial, gating.
Json checkSummary(const Rows& rows, verify::CheckId id) {
  std::size_t run = 0, passed = 0, failed_gating = 0;
  bool gating = false;
  const TrialRow* worst = nullptr;
  double worst_margin = kNaN;
  for (const auto* r : rows) {
    const CheckResult* c = r->findCheck(id);
    if (!c) continue;
    ++run;
    passed += c->pass;
    gating = gating || c->gating;
    failed_gating += c->gating && !c->pass;
    if (!worst || worseMargin(c->margin, worst_margin)) {
      worst = r;
      worst_margin = c->margin;
    }
  }
  Json s{{"run", run},
         {"passed", passed},
         {"failed", run - passed},
         {"failed_gating", failed_gating},
         {"gating", gating},
         {"worst_margin", number(worst_margin)}};
  s["worst"] = worst ? identify(*worst) : Json(nullptr);
  return s;
}

/// The candidate terms of a literal failure, in the order they are named.
std::vector<std::pair<std::string, double>> candidateTerms(const Explain& x,
                                                           const ClaimTerms& claim) {
  std::vector<std::pair<std::string, double>> t{
      {"Pi_flight", x.Pi_flight}, {"Pi_partial", x.Pi_partial}, {"Pi_budget", x.Pi_budget},
      {"Pi_rest", x.piRest()}};
  if (claim.W_rot) t.emplace_back("W_rot", x.W_rot);
  if (claim.U_plus) t.emplace_back("U_plus", x.U_plus);
  return t;
}

/// The worst trial's ledger terms and the one that explains the deficit (the largest
/// positive candidate), or null when none is positive.
Json explanation(const TrialRow& r, const ClaimTerms& claim) {
  const Explain& x = r.explain;
  Json e = identify(r);
  e["deficit"] = number(r.literal_deficit);
  e["Pi"] = number(x.Pi);
  e["Pi_flight"] = number(x.Pi_flight);
  e["Pi_partial"] = number(x.Pi_partial);
  e["Pi_budget"] = number(x.Pi_budget);
  e["Pi_rest"] = number(x.piRest());
  e["W_rot"] = number(x.W_rot);
  e["U_plus"] = number(x.U_plus);
  if (x.Pi_eps) e["Pi_eps"] = number(x.Pi_eps);
  if (x.Pi_hold) e["Pi_hold"] = number(x.Pi_hold);
  e["flight"] = x.flight;
  double sum = 0, best = 0;
  std::string dominant;
  for (const auto& [name, value] : candidateTerms(x, claim)) {
    if (std::isfinite(value)) sum += value;
    if (value > best) {
      best = value;
      dominant = name;
    }
  }
  e["terms_sum"] = sum;
  e["explained_by"] = dominant.empty() ? Json(nullptr) : Json(dominant);
  e["terms"] = Json::array();
  for (const auto& kv : candidateTerms(x, claim)) e["terms"].push_back(kv.first);
  return e;
}

/// The literal claim over the rows: fraction held, worst deficit and what explains it.
Json literalSummary(const Rows& rows, const ClaimTerms& claim) {
  std::size_t run = 0, held = 0;
  double sum = 0;
  std::string check;
  const TrialRow* worst = nullptr;
  bool worst_failed = false;
  for (const auto* r : rows) {
    const CheckResult* c = r->literalCheck();
    if (!c) continue;
    if (check.empty())
      check = r->findCheck(verify::CheckId::passivity_literal) ? "passivity_literal"
                                                                : "lyapunov_literal";
    ++run;
    held += c->pass;
    sum += r->literal_deficit;
    // The worst trial is the failed one with the largest deficit (any, if none failed).
    const bool better = !worst || (!c->pass && !worst_failed) ||
                        ((!c->pass) == worst_failed && r->literal_deficit > worst->literal_deficit);
    if (better) {
      worst = r;
      worst_failed = !c->pass;
    }
  }
  Json s{{"check", check.empty() ? Json(nullptr) : Json(check)},
         {"equation", claim.equation},
         {"claim", claim.literal},
         {"accounted", claim.accounted},
         {"run", run},
         {"held", held},
         {"held_fraction", number(fraction(held, run))},
         {"mean_deficit", number(run ? sum / static_cast<double>(run) : kNaN)}};
  s["worst"] = worst ? explanation(*worst, claim) : Json(nullptr);
  return s;
}

Json gasSummary(const Rows& rows) {
  std::size_t run = 0, converged = 0, at_rest = 0;
  std::vector<double> times, rates;
  std::map<std::string, std::size_t> causes;
  for (const auto* r : rows) {
    if (!r->gas.ran) continue;
    ++run;
    at_rest += r->gas.at_rest;
    if (std::isfinite(r->gas.decay_rate)) rates.push_back(r->gas.decay_rate);
    if (r->gas.converged) {
      ++converged;
      if (std::isfinite(r->gas.time)) times.push_back(r->gas.time);
    } else {
      ++causes[r->gas.causeName()];
    }
  }
  Json c = Json::object();
  for (const auto& [k, n] : causes) c[k] = n;
  return Json{{"run", run},
              {"converged", converged},
              {"converged_fraction", number(fraction(converged, run))},
              {"at_rest", at_rest},
              {"median_time", number(median(times))},
              {"median_decay_rate", number(median(rates))},
              {"causes", c}};
}

/// The linearization at the group's equilibrium: every trial of a configuration has the same
/// one (the equilibrium does not depend on the trial's perturbation), so the first's; null
/// when no row has one.
Json linearSummary(const Rows& rows) {
  for (const auto* r : rows)
    if (r->linear.ran) return linearJson(r->linear);
  return nullptr;
}

/// The largest finite V(T)/V(0) over the ok rows, or null.
Json worstVRatio(const Rows& rows) {
  const TrialRow* worst = nullptr;
  for (const auto* r : rows)
    if (r->ok && std::isfinite(r->final.V_ratio) &&
        (!worst || r->final.V_ratio > worst->final.V_ratio))
      worst = r;
  if (!worst) return nullptr;
  Json w = identify(*worst);
  w["value"] = worst->final.V_ratio;
  return w;
}

/// The mean over the rows that are measurements: finished, and not blown up (a run whose
/// energy exceeded 10 m g h says the law exploded there, not how large its deficit is).
double meanOf(const Rows& rows, const std::function<double(const TrialRow&)>& value) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto* r : rows)
    if (r->ok && !r->blew_up) {
      sum += value(*r);
      ++n;
    }
  return n ? sum / static_cast<double>(n) : kNaN;
}

Json summariseGroup(const Rows& rows) {
  const TrialRow& first = *rows.front();
  const ClaimTerms claim = claimTerms(first.law);
  Rows ok;
  for (const auto* r : rows)
    if (r->ok) ok.push_back(r);
  Json g = verify::rowConfiguration(first);
  g["trials"] = rows.size();
  g["ok"] = ok.size();
  g["errors"] = errorList(rows);
  Json checks = Json::object();
  for (verify::CheckId id : checkIds(ok)) checks[verify::checkInfo(id).name] = checkSummary(ok, id);
  g["checks"] = checks;
  g["literal"] = literalSummary(ok, claim);
  g["gas"] = gasSummary(ok);
  g["linear"] = linearSummary(rows);
  g["worst_V_ratio"] = worstVRatio(ok);
  // What the literal claim's deficit is made of, on average over the finished trials, by
  // cause [J] (blown-up trials included and counted: these are the suite's main trials,
  // not a convergence table).
  std::size_t blew = 0;
  for (const auto* r : ok) blew += r->blew_up;
  g["blew_up"] = blew;
  auto mean = [&](double TrialRow::*field) {
    double sum = 0;
    for (const auto* r : ok) sum += (*r).*field;
    return number(ok.empty() ? kNaN : sum / static_cast<double>(ok.size()));
  };
  auto meanExplain = [&](double Explain::*field) {
    double sum = 0;
    for (const auto* r : ok) sum += r->explain.*field;
    return number(ok.empty() ? kNaN : sum / static_cast<double>(ok.size()));
  };
  g["robot_energy"] = mean(&TrialRow::robot_energy);
  Json causes = Json::object();
  causes["deficit"] = mean(&TrialRow::literal_deficit);
  causes["deficit_settled"] = mean(&TrialRow::literal_deficit_settled);
  g["settle"] = first.settle;
  causes["Pi_hold"] = meanExplain(&Explain::Pi_hold);
  causes["Pi_eps"] = meanExplain(&Explain::Pi_eps);
  causes["Pi_budget"] = meanExplain(&Explain::Pi_budget);
  causes["Pi_flight"] = meanExplain(&Explain::Pi_flight);
  causes["Pi_partial"] = meanExplain(&Explain::Pi_partial);
  if (claim.W_rot) causes["W_rot"] = meanExplain(&Explain::W_rot);
  if (claim.U_plus) causes["U_plus"] = meanExplain(&Explain::U_plus);
  g["causes"] = causes;
  return g;
}

/// Rows grouped by `key`, groups in the order of their first row.
std::vector<Rows> groupBy(const std::vector<TrialRow>& rows,
                          const std::function<bool(const TrialRow&)>& keep,
                          const std::function<std::string(const TrialRow&)>& key) {
  std::vector<Rows> groups;
  std::map<std::string, std::size_t> index;
  for (const auto& r : rows) {
    if (!keep(r)) continue;
    const auto [it, inserted] = index.emplace(key(r), groups.size());
    if (inserted) groups.emplace_back();
    groups[it->second].push_back(&r);
  }
  return groups;
}

/// A main or experiment group: the whole configuration of the row (verify::rowConfiguration).
std::string mainKey(const TrialRow& r) { return verify::rowConfiguration(r).dump(); }

/// A study's key leaves out the setting it varies.
std::string studyKey(const TrialRow& r) {
  const std::string fixed = r.study == verify::Study::eps ? keyText(r.rate_hz) : keyText(r.eps);
  return r.law + "|" + enumToString(r.study) + "|" + enumToString(r.mode) + "|" +
         enumToString(r.pss) + "|" + fixed + "|" + enumToString(r.integrator) +
         "|" + keyText(r.accuracy) + "|" + r.family;
}

/// The setting a study row varies: ε [rad/s] or the control rate [Hz].
double variedSetting(const TrialRow& r) { return r.study == verify::Study::eps ? r.eps : *r.rate_hz; }

/// One setting of a study: means over its ok rows [J].
Json studyPoint(const Rows& rows) {
  const TrialRow& first = *rows.front();
  const char* setting = first.study == verify::Study::eps ? "eps" : "rate_hz";
  std::size_t errors = 0, blew_up = 0, run = 0, held = 0, failed = 0;
  for (const auto* r : rows) {
    errors += !r->ok;
    failed += r->ok && !r->gating_passed;
    blew_up += r->ok && r->blew_up;
    if (const CheckResult* c = r->literalCheck(); c && r->ok && !r->blew_up) run++, held += c->pass;
  }
  return Json{
      {setting, variedSetting(first)},
      {"trials", rows.size()},
      {"errors", errors},
      {"blew_up", blew_up},
      {"literal_run", run},
      {"literal_held", held},
      {"gating_failed", failed},
      {"mean_literal_deficit",
       number(meanOf(rows, [](const TrialRow& r) { return r.literal_deficit; }))},
      {"mean_Pi", number(meanOf(rows, [](const TrialRow& r) { return r.explain.Pi; }))},
      {"mean_W_rot", number(meanOf(rows, [](const TrialRow& r) { return r.explain.W_rot; }))}};
}
Json trendJson(const Json& points, const ClaimTerms& claim) {
  std::vector<double> deficit;
  double Pi = kNaN, W_rot = kNaN;
  for (const auto& p : points) {
    const double d = jsonNumber(p["mean_literal_deficit"]);
    if (!std::isfinite(d)) continue;  // no ok row at this setting
    deficit.push_back(d);
    Pi = jsonNumber(p["mean_Pi"]);
    W_rot = jsonNumber(p["mean_W_rot"]);
  }
  const Trend t = classifyTrend(deficit, Pi, W_rot, claim.W_rot);
  static const char* kinds[] = {"tends_to_zero", "does_not_tend_to_zero", "zero", "undetermined"};
  return Json{{"kind", kinds[static_cast<int>(t.kind)]},
              {"dominant", t.dominant.empty() ? Json(nullptr) : Json(t.dominant)},
              {"words", t.words}};
}

Json summariseStudy(const Rows& rows) {
  const TrialRow& first = *rows.front();
  const bool eps = first.study == verify::Study::eps;
  Json s{{"law", first.law},
         {"study", enumToString(first.study)},
         {"varied", eps ? "eps" : "rate_hz"},
         {"mode", enumToString(first.mode)},
         {"pss", enumToString(first.pss)}};
  if (eps)
    s["rate_hz"] = number(first.rate_hz);
  else
    s["eps"] = number(first.eps);
  s["integrator"] = enumToString(first.integrator);
  s["accuracy"] = number(first.accuracy);
  s["family"] = first.family;
  // Points from the coarsest setting to the finest: ε falling, rate rising.
  std::map<double, Rows> by_setting;
  for (const auto* r : rows) by_setting[variedSetting(*r)].push_back(r);
  Json points = Json::array();
  for (const auto& kv : by_setting) points.push_back(studyPoint(kv.second));
  if (eps) std::reverse(points.begin(), points.end());
  s["points"] = points;
  s["trend"] = trendJson(points, claimTerms(first.law));
  return s;
}

/// The headline (report.md's first table): per law, the paper's claim; whether it held
/// literally where the suite's own artifacts are removed (the finest setting of each
/// convergence study: the highest control rate, the smallest ε in continuous mode); and
/// what breaks it at the suite's default setting (its main ideal stance trials), by cause.
Json headline(const Json& groups, const Json& studies) {
  Json out = Json::array();
  std::set<std::string> seen;
  for (const Json& g : groups) {
    const std::string law = g["law"].get<std::string>();
    const std::string family = g["family"].get<std::string>();
    if (seen.count(law) || g["tier"] != "ideal" || family.rfind("stance", 0) != 0) continue;
    seen.insert(law);
    const ClaimTerms claim = claimTerms(law);
    Json h{{"law", law}, {"equation", claim.equation}, {"claim", claim.literal},
           {"robot_energy", g["robot_energy"]}};
    h["default"] = Json{{"mode", g["mode"]},       {"rate_hz", g["rate_hz"]}, {"pss", g["pss"]},
                        {"eps", g["eps"]},         {"family", family},
                        {"held_fraction", g["literal"]["held_fraction"]},
                        {"blew_up", g["blew_up"]}, {"causes", g["causes"]},
                        {"linear", g["linear"]}};
    std::size_t run = 0, held = 0;
    Json settings = Json::array();
    for (const Json& st : studies) {
      if (st["law"] != law || st["points"].empty()) continue;
      const Json& p = st["points"].back();  // the finest setting
      run += p.value("literal_run", 0);
      held += p.value("literal_held", 0);
      Json w{{"study", st["study"]}, {"mode", st["mode"]}, {"pss", st["pss"]},
             {"mean_literal_deficit", p["mean_literal_deficit"]}, {"mean_Pi", p["mean_Pi"]},
             {"mean_W_rot", p["mean_W_rot"]}, {"blew_up", p.value("blew_up", 0)}};
      w[st["study"] == "eps" ? "eps" : "rate_hz"] = st["study"] == "eps" ? p["eps"] : p["rate_hz"];
      settings.push_back(w);
    }
    h["artifact_free"] = Json{{"run", run}, {"held", held}, {"settings", settings}};
    out.push_back(h);
  }
  return out;
}

/// One experiment on one law (docs/theory.md section 8.4): its group summary, what it
/// isolates, its expectation and how many trials met it, and the conclusion its outcome
/// draws: if_holds when the claim held in every trial, if_fails when it failed in every
/// one, "mixed" otherwise.
Json summariseExperiment(const Rows& rows) {
  Json g = summariseGroup(rows);
  const TrialRow& first = *rows.front();
  g["expect"] = first.expect;
  g["finding"] = first.finding;
  g["isolates"] = first.isolates;
  std::size_t run = 0, held = 0, met = 0, expected = 0;
  for (const auto* r : rows) {
    if (!r->ok) continue;
    const CheckResult* c =
        first.finding == "gas" ? r->findCheck(verify::CheckId::gas) : r->literalCheck();
    if (!c) continue;
    ++run;
    held += c->pass;
    if (const CheckResult* e = r->findCheck(verify::CheckId::expectation))
      ++expected, met += e->pass;
  }
  g["claim_run"] = run;
  g["claim_held"] = held;
  g["expectation_run"] = expected;
  g["expectation_met"] = met;
  g["conclusion"] = run == 0 ? "no trial finished"
                    : held == run ? first.if_holds
                    : held == 0   ? first.if_fails
                                  : "mixed: the claim held in " + std::to_string(held) + " of " +
                                        std::to_string(run) + " trials";
  return g;
}

/// Every gating check that failed, and every error row (its checks could not be run).
Json gatingFailures(const std::vector<TrialRow>& rows) {
  Json out = Json::array();
  for (const auto& r : rows) {
    Json id{{"job", r.job}, {"study", enumToString(r.study)}};
    id.update(verify::rowConfiguration(r));
    id["trial"] = r.trial;
    id["seed"] = std::to_string(r.seed);
    if (!r.ok) {
      // A convergence-study run or an experiment without an expectation that could not
      // finish (an explosion, a budget) is a finding about the law at that setting, shown in
      // its table; a main trial or a control that could not finish is a gating failure.
      if (r.study != verify::Study::main &&
          !(r.study == verify::Study::experiment && r.expect != "none"))
        continue;
      Json e = id;
      e["check"] = nullptr;
      e["error"] = r.error;
      out.push_back(e);
      continue;
    }
    Rows one{&r};
    for (verify::CheckId check : checkIds(one)) {
      const std::string& name = verify::checkInfo(check).name;
      const CheckResult& c = *r.findCheck(check);
      if (!c.gating || c.pass) continue;
      Json f = id;
      f["check"] = name;
      f["margin"] = number(c.margin);
      f["worst"] = number(c.worst);
      f["tol"] = number(c.tol);
      const std::string hint = accuracyHint(name, c.worst, c.tol, r.accuracy, enumToString(r.study));
      if (!hint.empty()) f["hint"] = hint;
      out.push_back(f);
    }
  }
  return out;
}

/// A field that is usually the same for every row: the value, or "mixed", and the list.
void uniformField(Json& s, const std::string& name, const std::string& plural,
                  const std::vector<Json>& values) {
  std::vector<Json> seen;
  for (const auto& v : values)
    if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
  s[name] = seen.empty() ? Json(nullptr) : seen.size() == 1 ? seen.front() : Json("mixed");
  s[plural] = seen;
}

}  // namespace

Json summarise(std::vector<TrialRow> rows) {
  sortByJob(rows);
  Json s{{"schema", "walker-verify-summary"}, {"schema_version", 1}};
  s["suite"] = rows.empty() ? Json(nullptr) : Json(rows.front().suite);
  s["master_seed"] = rows.empty() ? Json(nullptr) : Json(std::to_string(rows.front().master_seed));
  std::vector<Json> versions, integrators, accuracies;
  for (const auto& r : rows) {
    versions.emplace_back(r.version);
    integrators.emplace_back(enumToString(r.integrator));
    accuracies.push_back(number(r.accuracy));
  }
  uniformField(s, "version", "versions", versions);
  uniformField(s, "integrator", "integrators", integrators);
  uniformField(s, "accuracy", "accuracies", accuracies);
  // The gains (README.md, "Gains that fit the robot"); the maps' points are their own grid.
  std::vector<Json> gains;
  for (const auto& r : rows)
    if (r.study != verify::Study::map) gains.emplace_back(r.gains);
  uniformField(s, "gains", "gains_all", gains);
  const auto missing = missingJobs(rows);
  s["jobs_total"] = rows.empty() ? 0 : rows.front().jobs_total;
  s["rows"] = rows.size();
  s["complete"] = !rows.empty() && missing.empty();
  s["missing_jobs"] = missing.size();
  const Json failures = gatingFailures(rows);
  std::size_t errors = 0, study_errors = 0;
  for (const auto& r : rows) (r.study == verify::Study::main ? errors : study_errors) += !r.ok;
  s["gating_passed"] = !rows.empty() && failures.empty();  // no rows: nothing was verified
  s["errors"] = errors;              // main trials: gating
  s["study_errors"] = study_errors;  // convergence-study runs: findings
  s["gating_failures"] = failures;
  Json groups = Json::array();
  for (const auto& g : groupBy(
           rows, [](const TrialRow& r) { return r.study == verify::Study::main; }, mainKey))
    groups.push_back(summariseGroup(g));
  s["groups"] = groups;
  Json studies = Json::array();
  for (const auto& g : groupBy(
           rows, [](const TrialRow& r) { return r.study == verify::Study::eps || r.study == verify::Study::rate; },
           studyKey))
    studies.push_back(summariseStudy(g));
  s["studies"] = studies;
  Json exps = Json::array();
  for (const auto& g : groupBy(
           rows, [](const TrialRow& r) { return r.study == verify::Study::experiment; }, mainKey))
    exps.push_back(summariseExperiment(g));
  s["experiments"] = exps;
  s["maps"] = mapsSummary(rows);
  s["headline"] = headline(groups, studies);
  return s;
}

}  // namespace walker::report
