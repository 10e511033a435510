// Reading trials.jsonl, merging shards, summary.json, report.md and plots (report.hpp).
#include <walker/verification/report.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <sstream>
#include <utility>

#include <walker/controller/law_table.hpp>
#include <walker/controller/laws.hpp>
#include <walker/io/files.hpp>
#include <walker/io/gnuplot.hpp>
#include <walker/io/process.hpp>
#include <walker/verification/checks.hpp>
#include <walker/verification/paper_claims.hpp>

namespace walker::report {

// =========================================================================================
// Merging

namespace {

/// Throws if `value(row)` differs between rows, naming both values and rows.
void requireSame(const std::vector<TrialRow>& rows, const std::string& what,
                 const std::function<std::string(const TrialRow&)>& value) {
  if (rows.empty()) return;
  const std::string first = value(rows.front());
  for (const auto& r : rows) {
    const std::string v = value(r);
    if (v != first)
      throw ReportError("cannot combine rows of different runs: " + what + " " + first + " (" +
                        rows.front().where + ") but " + v + " (" + r.where + ")");
  }
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

/// The distinct values of `value(row)`, in row order.
std::vector<std::string> distinct(const std::vector<TrialRow>& rows,
                                  const std::function<std::string(const TrialRow&)>& value) {
  std::vector<std::string> out;
  for (const auto& r : rows) {
    std::string v = value(r);
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(std::move(v));
  }
  return out;
}

/// The two rows agree on everything but timing.
bool sameApartFromTiming(const TrialRow& a, const TrialRow& b) { return a.text == b.text; }

}  // namespace

std::vector<std::string> checkSameRun(const std::vector<TrialRow>& rows,
                                      const MergeOptions& options) {
  requireSame(rows, "suite", [](const TrialRow& r) { return quoted(r.suite); });
  requireSame(rows, "master seed", [](const TrialRow& r) { return std::to_string(r.master_seed); });
  requireSame(rows, "jobs_total", [](const TrialRow& r) { return std::to_string(r.jobs_total); });
  std::vector<std::string> warnings;
  const auto versions = distinct(rows, [](const TrialRow& r) { return r.version; });
  if (versions.size() > 1) {
    std::string list;
    for (const auto& v : versions) {
      const auto it =
          std::find_if(rows.begin(), rows.end(), [&](const TrialRow& r) { return r.version == v; });
      list += (list.empty() ? "" : ", ") + quoted(v) + " (" + it->where + ")";
    }
    if (!options.allow_version_mismatch)
      throw ReportError("the rows were produced by different versions of the code: " + list +
                        ". Rerun the shards from one build, or pass "
                        "--allow-version-mismatch to merge them anyway.");
    warnings.push_back("versions differ (merged with --allow-version-mismatch): " + list);
  }
  return warnings;
}

void checkNoDuplicateJobs(const std::vector<TrialRow>& rows) {
  std::map<long, const TrialRow*> first;
  std::vector<std::string> found;
  std::size_t count = 0;
  for (const auto& r : rows) {
    const auto [it, inserted] = first.emplace(r.job, &r);
    if (inserted) continue;
    ++count;
    if (found.size() < 5)
      found.push_back("job " + std::to_string(r.job) + " in " + it->second->where + " and " +
                      r.where +
                      (sameApartFromTiming(*it->second, r) ? " (the rows agree apart from timing)"
                                                           : " (and the rows differ)"));
  }
  if (count == 0) return;
  std::string msg = std::to_string(count) + " duplicate job" + (count > 1 ? "s" : "") +
                    " (each job must come from exactly one shard): ";
  for (std::size_t i = 0; i < found.size(); ++i) msg += (i ? "; " : "") + found[i];
  if (count > found.size()) msg += "; ...";
  throw ReportError(msg);
}

std::vector<long> missingJobs(const std::vector<TrialRow>& rows) {
  if (rows.empty()) return {};
  std::vector<bool> seen(static_cast<std::size_t>(rows.front().jobs_total), false);
  for (const auto& r : rows)
    if (r.job >= 0 && r.job < static_cast<long>(seen.size())) seen[r.job] = true;
  std::vector<long> missing;
  for (std::size_t j = 0; j < seen.size(); ++j)
    if (!seen[j]) missing.push_back(static_cast<long>(j));
  return missing;
}

void checkNoMissingJobs(const std::vector<TrialRow>& rows) {
  const auto missing = missingJobs(rows);
  if (missing.empty()) return;
  std::string list;
  for (std::size_t i = 0; i < missing.size() && i < 10; ++i)
    list += (i ? ", " : "") + std::to_string(missing[i]);
  if (missing.size() > 10) list += ", ...";
  throw ReportError(std::to_string(missing.size()) + " of " +
                    std::to_string(rows.front().jobs_total) + " jobs missing (job " + list +
                    "): a shard is missing or did not finish");
}

void sortByJob(std::vector<TrialRow>& rows) {
  std::stable_sort(rows.begin(), rows.end(),
                   [](const TrialRow& a, const TrialRow& b) { return a.job < b.job; });
}

// =========================================================================================
// What each law claims (controller/laws.hpp), for naming the terms that explain a failure

namespace {

struct ClaimTerms {
  int equation = 0;  ///< the paper's inequality, 0 if unknown
  std::string literal, accounted;
  bool W_rot = true;   ///< W_rot enters the literal claim's deficit
  bool U_plus = true;  ///< U⁺ enters it
};

/// An unknown law id gets every term as a candidate.
ClaimTerms claimTerms(const std::string& law) {
  ClaimTerms t;
  control::LawId id;
  try {
    id = control::parseLawId(law);
  } catch (const std::invalid_argument&) {
    return t;
  }
  // A registered law has no claim in the paper: its own, labelled as such.
  const bool paper = control::isBuiltinLaw(id);
  const control::Claim& c = paper ? verify::paperClaim(id) : control::lawInfo(id).claim;
  t.equation = c.paper_equation;
  t.literal = control::lawInfo(id).claim.literal;
  t.accounted = control::lawInfo(id).claim.accounted;
  if (!paper) t.literal += " (declared by the user, not the paper's)";
  if (c.kind == control::Claim::Kind::passivity) {
    t.W_rot = c.literal_minus_W_rot;
    t.U_plus = false;
  } else {
    t.W_rot = c.W_rot;
    t.U_plus = c.U;
  }
  return t;
}

// =========================================================================================
// Summary helpers

/// NaN and infinities as JSON null.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json number(const std::optional<double>& v) { return v ? number(*v) : Json(nullptr); }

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

/// The configuration a group shares.
Json configuration(const TrialRow& r) {
  return Json{{"law", r.law},
              {"mode", r.mode},
              {"pss", r.pss},
              {"eps", number(r.eps)},
              {"rate_hz", number(r.rate_hz)},
              {"integrator", r.integrator},
              {"accuracy", number(r.accuracy)},
              {"tier", r.tier},
              {"gaf", r.gaf},
              {"torque_scale", r.torque_scale},
              {"family", r.family}};
}

/// Check names in report order: the gating checks of checks.hpp, the claims, GAS.
const std::vector<std::string>& canonicalChecks() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const verify::CheckInfo& c : verify::kChecks) v.emplace_back(c.name);
    v.emplace_back("gas");
    return v;
  }();
  return names;
}

/// Check names of these rows: the canonical ones first, then any others by name.
std::vector<std::string> checkNames(const std::vector<const TrialRow*>& rows) {
  std::set<std::string> seen;
  for (const auto* r : rows)
    for (const auto& kv : r->checks) seen.insert(kv.first);
  std::vector<std::string> out;
  for (const auto& n : canonicalChecks())
    if (seen.erase(n)) out.push_back(n);
  out.insert(out.end(), seen.begin(), seen.end());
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
Json checkSummary(const Rows& rows, const std::string& name) {
  std::size_t run = 0, passed = 0, failed_gating = 0;
  bool gating = false;
  const TrialRow* worst = nullptr;
  double worst_margin = kNaN;
  for (const auto* r : rows) {
    const CheckResult* c = r->findCheck(name);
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
      {"Pi_flight", x.Pi_flight}, {"Pi_budget", x.Pi_budget}, {"Pi_rest", x.piRest()}};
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
      check = r->findCheck("passivity_literal") ? "passivity_literal" : "lyapunov_literal";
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
      ++causes[r->gas.cause_kind];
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
  Json g = configuration(first);
  g["trials"] = rows.size();
  g["ok"] = ok.size();
  g["errors"] = errorList(rows);
  Json checks = Json::object();
  for (const auto& name : checkNames(ok)) checks[name] = checkSummary(ok, name);
  g["checks"] = checks;
  g["literal"] = literalSummary(ok, claim);
  g["gas"] = gasSummary(ok);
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
  causes["Pi_hold"] = meanExplain(&Explain::Pi_hold);
  causes["Pi_eps"] = meanExplain(&Explain::Pi_eps);
  causes["Pi_budget"] = meanExplain(&Explain::Pi_budget);
  causes["Pi_flight"] = meanExplain(&Explain::Pi_flight);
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

/// The realistic tier's settings (absent in ideal rows): tier, GAF source, torque scale.
std::string tierKey(const TrialRow& r) {
  return r.tier + "|" + r.gaf + "|" + keyText(r.torque_scale);
}

std::string mainKey(const TrialRow& r) {
  return r.law + "|" + r.mode + "|" + r.pss + "|" + keyText(r.eps) + "|" + keyText(r.rate_hz) +
         "|" + r.integrator + "|" + keyText(r.accuracy) + "|" + tierKey(r) + "|" + r.family;
}

/// A study's key leaves out the setting it varies.
std::string studyKey(const TrialRow& r) {
  const std::string fixed = r.study == "eps" ? keyText(r.rate_hz) : keyText(r.eps);
  return r.law + "|" + r.study + "|" + r.mode + "|" + r.pss + "|" + fixed + "|" + r.integrator +
         "|" + keyText(r.accuracy) + "|" + r.family;
}

/// The setting a study row varies: ε [rad/s] or the control rate [Hz].
double variedSetting(const TrialRow& r) { return r.study == "eps" ? r.eps : *r.rate_hz; }

/// One setting of a study: means over its ok rows [J].
Json studyPoint(const Rows& rows) {
  const TrialRow& first = *rows.front();
  const char* setting = first.study == "eps" ? "eps" : "rate_hz";
  std::size_t errors = 0, blew_up = 0, run = 0, held = 0;
  for (const auto* r : rows) {
    errors += !r->ok;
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
      {"mean_literal_deficit",
       number(meanOf(rows, [](const TrialRow& r) { return r.literal_deficit; }))},
      {"mean_Pi", number(meanOf(rows, [](const TrialRow& r) { return r.explain.Pi; }))},
      {"mean_W_rot", number(meanOf(rows, [](const TrialRow& r) { return r.explain.W_rot; }))}};
}

double jsonNumber(const Json& v) { return v.is_number() ? v.get<double>() : kNaN; }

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
  const bool eps = first.study == "eps";
  Json s{{"law", first.law},
         {"study", first.study},
         {"varied", eps ? "eps" : "rate_hz"},
         {"mode", first.mode},
         {"pss", first.pss}};
  if (eps)
    s["rate_hz"] = number(first.rate_hz);
  else
    s["eps"] = number(first.eps);
  s["integrator"] = first.integrator;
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
                        {"blew_up", g["blew_up"]}, {"causes", g["causes"]}};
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

/// Every gating check that failed, and every error row (its checks could not be run).
Json gatingFailures(const std::vector<TrialRow>& rows) {
  Json out = Json::array();
  for (const auto& r : rows) {
    Json id{{"job", r.job}, {"study", r.study}};
    id.update(configuration(r));
    id["trial"] = r.trial;
    id["seed"] = std::to_string(r.seed);
    if (!r.ok) {
      // A convergence-study run that could not finish (an explosion, a budget) is a
      // finding about the law at that setting, shown in its study's table; a main trial
      // that could not finish is a gating failure.
      if (r.study != "main") continue;
      Json e = id;
      e["check"] = nullptr;
      e["error"] = r.error;
      out.push_back(e);
      continue;
    }
    Rows one{&r};
    for (const auto& name : checkNames(one)) {
      const CheckResult& c = r.checks.at(name);
      if (!c.gating || c.pass) continue;
      Json f = id;
      f["check"] = name;
      f["margin"] = number(c.margin);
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

Trend classifyTrend(const std::vector<double>& deficit, double Pi_finest, double W_rot_finest,
                    bool W_rot_applies) {
  Trend t;
  if (deficit.size() < 2) {
    t.words = "undetermined: fewer than two settings ran";
    return t;
  }
  if (std::all_of(deficit.begin(), deficit.end(), [](double d) { return d == 0; })) {
    t.kind = Trend::Kind::zero;
    t.words = "is zero at every setting: the literal claim held";
    return t;
  }
  bool decreasing = true;
  for (std::size_t i = 1; i < deficit.size(); ++i)
    decreasing = decreasing && deficit[i] <= deficit[i - 1];
  if (decreasing && deficit.back() < 0.1 * deficit.front()) {
    t.kind = Trend::Kind::tends_to_zero;
    t.words = "tends to zero";
    return t;
  }
  t.kind = Trend::Kind::does_not_tend_to_zero;
  const bool rot = W_rot_applies && W_rot_finest > Pi_finest;
  t.dominant = rot ? "W_rot" : "Pi";
  char buf[160];
  std::snprintf(buf, sizeof buf, " (at the finest setting W_rot = %.3g J, \xCE\xA0 = %.3g J)",
                W_rot_finest, Pi_finest);
  t.words = std::string("does not tend to zero: dominated by ") + (rot ? "W_rot" : "\xCE\xA0") +
            (W_rot_applies ? buf : "");
  if (!W_rot_applies) {
    std::snprintf(buf, sizeof buf, " (\xCE\xA0 = %.3g J at the finest setting)", Pi_finest);
    t.words += buf;
  }
  return t;
}

Json summarise(std::vector<TrialRow> rows) {
  sortByJob(rows);
  Json s{{"schema", "walker-verify-summary"}, {"schema_version", 1}};
  s["suite"] = rows.empty() ? Json(nullptr) : Json(rows.front().suite);
  s["master_seed"] = rows.empty() ? Json(nullptr) : Json(std::to_string(rows.front().master_seed));
  std::vector<Json> versions, integrators, accuracies;
  for (const auto& r : rows) {
    versions.emplace_back(r.version);
    integrators.emplace_back(r.integrator);
    accuracies.push_back(number(r.accuracy));
  }
  uniformField(s, "version", "versions", versions);
  uniformField(s, "integrator", "integrators", integrators);
  uniformField(s, "accuracy", "accuracies", accuracies);
  const auto missing = missingJobs(rows);
  s["jobs_total"] = rows.empty() ? 0 : rows.front().jobs_total;
  s["rows"] = rows.size();
  s["complete"] = !rows.empty() && missing.empty();
  s["missing_jobs"] = missing.size();
  const Json failures = gatingFailures(rows);
  std::size_t errors = 0, study_errors = 0;
  for (const auto& r : rows) (r.study == "main" ? errors : study_errors) += !r.ok;
  s["gating_passed"] = !rows.empty() && failures.empty();  // no rows: nothing was verified
  s["errors"] = errors;              // main trials: gating
  s["study_errors"] = study_errors;  // convergence-study runs: findings
  s["gating_failures"] = failures;
  Json groups = Json::array();
  for (const auto& g : groupBy(
           rows, [](const TrialRow& r) { return r.study == "main"; }, mainKey))
    groups.push_back(summariseGroup(g));
  s["groups"] = groups;
  Json studies = Json::array();
  for (const auto& g : groupBy(
           rows, [](const TrialRow& r) { return r.study != "main"; }, studyKey))
    studies.push_back(summariseStudy(g));
  s["studies"] = studies;
  s["headline"] = headline(groups, studies);
  return s;
}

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
         fmt(g.value("torque_scale", 1.0));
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

/// Markdown table row; '|' and line breaks inside a cell (an error reason) are escaped.
std::string tableRow(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const auto& c : cells) {
    s += " ";
    for (char ch : c)
      s += ch == '|'                  ? std::string("\\|")
           : ch == '\n' || ch == '\r' ? std::string(" ")
                                      : std::string(1, ch);
    s += " |";
  }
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
                  joules(w["Pi_flight"]) + ", PSS budget " + joules(w["Pi_budget"]) + ", " + kEps +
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
  std::string s = "- **" + g["law"].get<std::string>() + "** (" +
                  configurationText(g, with_integrator) + "; " + g["family"].get<std::string>() +
                  "): " + literalName(lit);
  if (!lit["claim"].get<std::string>().empty()) s += " `" + lit["claim"].get<std::string>() + "`";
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
// Plots

namespace {

/// Text quoted for a gnuplot script (io/gnuplot.hpp).
constexpr auto& gpString = io::gnuplotString;

/// Law ids as file names.
std::string fileStem(const std::string& law) {
  std::string s;
  for (char c : law)
    s += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return s.empty() ? "law" : s;
}

/// Writes `file` atomically (io/files.hpp); a failure is a ReportError naming the file.
void writeFile(const fs::path& file, const std::string& text) {
  try {
    io::writeFileAtomically(file, text);
  } catch (const io::WriteError& e) {
    throw ReportError(e.what());
  }
}

/// A positive value for a log axis, else gnuplot's missing marker.
std::string logValue(const Json& v) {
  const double x = std::fabs(jsonNumber(v));
  if (!(x > 0) || !std::isfinite(x)) return "?";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

struct Panel {
  std::string title, xlabel;
  std::vector<int> columns;  ///< data columns (2..4) with some positive value
};

/// One study as a .dat block (x, deficit, |Π|, |W_rot|) and its panel.
Panel studyBlock(const Json& study, std::ostringstream& dat) {
  Panel p;
  const bool eps = study["study"] == "eps";
  p.title = std::string(eps ? "\xCE\xB5 study" : "control-rate study") + " (" +
            study["mode"].get<std::string>() + ", " + study["pss"].get<std::string>() + ", " +
            study["family"].get<std::string>() + ")";
  p.xlabel = eps ? "\xCE\xB5 [rad/s]" : "control rate [Hz]";
  const char* setting = eps ? "eps" : "rate_hz";
  const char* keys[] = {"mean_literal_deficit", "mean_Pi", "mean_W_rot"};
  dat << "# " << study["study"].get<std::string>() << " " << study["mode"].get<std::string>() << " "
      << study["pss"].get<std::string>() << " " << study["family"].get<std::string>()
      << "\n# x deficit |Pi| |W_rot|\n";
  bool has[3] = {false, false, false};
  for (const auto& pt : study["points"]) {
    dat << logValue(pt[setting]);
    for (int k = 0; k < 3; ++k) {
      const std::string v = logValue(pt[keys[k]]);
      has[k] = has[k] || (v != "?" && logValue(pt[setting]) != "?");
      dat << " " << v;
    }
    dat << "\n";
  }
  dat << "\n\n";
  for (int k = 0; k < 3; ++k)
    if (has[k]) p.columns.push_back(k + 2);
  return p;
}

/// The gnuplot script for one law's panels.
std::string gnuplotScript(const std::string& law, const std::string& stem,
                          const std::vector<Panel>& panels) {
  static const char* titles[] = {"", "", "literal deficit", "|\xCE\xA0|", "|W_{rot}|"};
  // Distinct dashes and points, so that coinciding curves stay visible.
  static const char* styles[] = {"", "", "lw 2 pt 7 lc rgb 'black'", "dt 2 pt 5 lc rgb '#1f77b4'",
                                 "dt 3 pt 9 lc rgb '#d62728'"};
  std::ostringstream gp;
  gp << "set terminal pngcairo enhanced size 900," << 60 + 320 * panels.size() << " font ',10'\n"
     << "set encoding utf8\nset output " << gpString(stem + ".png")
     << "\nset datafile missing '?'\n"
     << "set logscale xy\nset grid\nset key outside right top\nset ylabel 'energy [J]'\n"
     << "set format y '10^{%L}'\n"
     << "set multiplot layout " << panels.size() << ",1 title "
     << gpString(law + ": literal deficit and ledger terms (means over trials)") << "\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    gp << "set title " << gpString(panels[i].title) << "\nset xlabel "
       << gpString(panels[i].xlabel) << "\nplot ";
    for (std::size_t c = 0; c < panels[i].columns.size(); ++c) {
      const int col = panels[i].columns[c];
      gp << (c ? ", " : "") << gpString(stem + ".dat") << " index " << i << " using 1:" << col
         << " with linespoints " << styles[col] << " title " << gpString(titles[col]);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace

PlotOutcome writePlots(const Json& summary, const fs::path& out_dir, const ReportOptions& options) {
  PlotOutcome outcome;
  outcome.requested = options.plots;
  if (!options.plots || summary["studies"].empty()) return outcome;
  const fs::path plots = out_dir / "plots";
  fs::create_directories(plots);
  outcome.gnuplot_found = !io::findProgram(options.gnuplot).empty();
  if (!outcome.gnuplot_found)
    outcome.problems.push_back("gnuplot (`" + options.gnuplot +
                               "`) not found: plots skipped; the .dat and .gp files are in plots/");
  std::vector<std::string> laws;
  for (const auto& s : summary["studies"]) {
    const std::string law = s["law"].get<std::string>();
    if (std::find(laws.begin(), laws.end(), law) == laws.end()) laws.push_back(law);
  }
  for (const auto& law : laws) {
    std::ostringstream dat;
    std::vector<Panel> panels;
    for (const auto& s : summary["studies"]) {
      if (s["law"] != law) continue;
      std::ostringstream block;
      Panel p = studyBlock(s, block);
      if (p.columns.empty()) continue;  // nothing positive to put on a log scale
      dat << block.str();
      panels.push_back(p);
    }
    if (panels.empty()) {
      outcome.problems.push_back(law + ": nothing to plot on a log scale (every value is zero)");
      continue;
    }
    const std::string stem = fileStem(law);
    writeFile(plots / (stem + ".dat"), dat.str());
    writeFile(plots / (stem + ".gp"), gnuplotScript(law, stem, panels));
    if (!outcome.gnuplot_found) continue;
    const std::string problem = io::runGnuplot(options.gnuplot, plots, stem, "plots");
    if (problem.empty())
      outcome.png_by_law[law] = "plots/" + stem + ".png";
    else
      outcome.problems.push_back(problem);
  }
  return outcome;
}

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
     << "Suite `" << (s["suite"].is_string() ? s["suite"].get<std::string>() : "n/a")
     << "`, master seed " << plain(s["master_seed"]) << ", version "
     << uniformText(s, "version", "versions");
  if (s["version"] == "mixed") md << " (**mixed versions**)";
  md << "; integrator " << uniformText(s, "integrator", "integrators") << ", accuracy "
     << uniformText(s, "accuracy", "accuracies") << ".\n\n";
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
  for (const auto& n : notes) md << "> " << n << "\n>\n";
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
         "- **Π**: power the law asked for and did not get (q̇ᵀτ_applied - q̇ᵀτ_rest - σ), split by "
         "cause: **Π_eps** (the PSS inactive or regularised below ε), **Π_budget** (the PSS budget "
         "clamp), **Π_hold** (the zero-order hold between samples, and actuator limits); "
         "**Π_flight** is the part accrued while no foot touched the ground.\n"
         "- **U⁺**: law (36)'s withheld dissipation that no fall of κ paid for.\n"
         "- **Literal claim**: the paper's inequality as stated; **accounted claim**: the same with "
         "Π, W_rot and U⁺ joining the supply, implied by closure.\n"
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
      {"W_rot", "W_rot (base rotation, missing from the decoupled model)"},
      {"U_plus", "U\xE2\x81\xBA (withheld dissipation κ did not pay)"}};
  return words.at(name) + " " + joules(value);
}

std::string percentOf(const Json& v, const Json& scale) {
  if (!v.is_number() || !scale.is_number() || scale.get<double>() <= 0) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, " (%.0f %%)", 100 * v.get<double>() / scale.get<double>());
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
                  "deficit there", "what breaks it at the default setting"})
     << tableRule(5);
  for (const Json& h : rows) {
    const Json& af = h["artifact_free"];
    const Json& scale = h["robot_energy"];
    std::string holds = "not studied";
    std::string there;
    if (af["run"].get<int>() > 0) {
      holds = std::string(af["held"] == af["run"] ? "**yes** " : "**no** ") + af["held"].dump() + "/" +
              af["run"].dump();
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
    for (const char* k : {"Pi_hold", "Pi_eps", "Pi_budget", "Pi_flight", "W_rot", "U_plus"})
      if (c.contains(k) && c[k].is_number() && std::abs(c[k].get<double>()) > 1e-6)
        terms.emplace_back(c[k].get<double>(), causeWords(k, c[k]) + percentOf(c[k], scale));
    std::sort(terms.begin(), terms.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::string breaks = "deficit " + joules(c["deficit"]) + percentOf(c["deficit"], scale) +
                         " (held in " + percent(d["held_fraction"]) + ")";
    for (std::size_t i = 0; i < terms.size(); ++i) breaks += (i ? "; " : ": ") + terms[i].second;
    if (d["blew_up"].get<int>() > 0)
      breaks += "; " + d["blew_up"].dump() + " of its trials blew up (energy over 10 m g h)";
    md << tableRow({h["law"].get<std::string>(),
                    (h["equation"].get<int>() ? "(" + h["equation"].dump() + ") " : std::string()) +
                        "`" + h["claim"].get<std::string>() + "`",
                    holds,
                    there.empty() ? "-" : there, breaks});
  }
  md << "\n";
  return md.str();
}

/// What each check catches, one line each (checks.hpp kChecks).
std::string checksSection() {
  std::ostringstream md;
  md << "## The checks\n\nEach gating check exists to catch one kind of error:\n\n";
  for (const verify::CheckInfo& c : verify::kChecks) md << "- `" << c.name << "`: " << c.catches << ".\n";
  md << "- `gas`: the stability claims (8), (10), (15), (27), (36) observed: does the motion die "
        "out, and is the rest the desired equilibrium? A finding unless the suite's `expect` "
        "gates it.\n\n";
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
                    gas["median_decay_rate"].is_number() ? fmt(gas["median_decay_rate"]) + " /s" : "-",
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
     << ", " << slowest->mode << ", seed " << slowest->seed << "), " << fmt(slowest->wall_seconds)
     << " s.\n";
  return md.str();
}

}  // namespace

std::string renderReport(const Json& summary, const std::vector<TrialRow>& rows,
                         const PlotOutcome& plots, const std::vector<std::string>& notes) {
  return headerSection(summary, notes) + glossarySection() + headlineSection(summary) +
         gatingSection(summary) + summarySection(summary) + checksSection() + gasSection(summary) +
         errorSection(summary) + explanationSection(summary) + studiesSection(summary, plots) +
         timingSection(rows);
}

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
  fs::create_directories(out_dir);
  writeTrialsJsonl(rows, out_dir / "trials.jsonl");
  notes.push_back(provenance + ".");
  notes.insert(notes.end(), result.warnings.begin(), result.warnings.end());
  result.rows = rows.size();
  result.summary = writeSummaryAndReport(rows, out_dir, report_options, notes);
  return result;
}

void printSummaryTable(const Json& summary, std::ostream& out) {
  // Columns: the independent checks (one letter each would be cryptic; short names).
  const std::vector<std::pair<const char*, const char*>> cols = {
      {"physics", "physics"},   {"closure", "closure"}, {"claims", "claims"},
      {"measurement", "meas"},  {"replay", "replay"},   {"pss", "pss"},
      {"pi_causes", "pi-cause"}, {"rates", "rates"},    {"law36", "law36"}};
  char line[512];
  std::string head = "law   configuration              family  trials errors";
  for (const auto& c : cols) {
    std::snprintf(line, sizeof line, " %8s", c.second);
    head += line;
  }
  head += "  accounted   literal    GAS\n";
  out << head;
  for (const auto& g : summary.value("groups", Json::array())) {
    const Json checks = g.value("checks", Json::object());
    auto frac = [&](const std::string& check) -> std::string {
      if (!checks.contains(check)) return "-";
      return std::to_string(checks[check].value("passed", 0)) + "/" +
             std::to_string(checks[check].value("run", 0));
    };
    auto either = [&](const char* a, const char* b) { return frac(a) != "-" ? frac(a) : frac(b); };
    // A short label: mode and rate, PSS form; realistic: GAF source and torque scale.
    std::string config = g.value("mode", "") == "sampled"
                             ? std::to_string(static_cast<int>(jsonNumber(g["rate_hz"]))) + " Hz"
                             : "continuous";
    config += " " + g.value("pss", "").substr(0, 3);
    if (g.value("tier", "ideal") == "realistic") {
      char t[64];
      std::snprintf(t, sizeof t, " %s x%g", g.value("gaf", "").c_str(),
                    g.value("torque_scale", 1.0));
      config += t;
    }
    std::snprintf(line, sizeof line, "%-5s %-26s %-7s %6d %6zu", g.value("law", "").c_str(),
                  config.c_str(), g.value("family", "").c_str(), g.value("trials", 0),
                  g.value("errors", Json::array()).size());
    std::string row = line;
    for (const auto& c : cols) {
      std::snprintf(line, sizeof line, " %8s", frac(c.first).c_str());
      row += line;
    }
    std::snprintf(line, sizeof line, "  %9s %9s %6s\n",
                  either("passivity_accounted", "lyapunov_accounted").c_str(),
                  either("passivity_literal", "lyapunov_literal").c_str(), frac("gas").c_str());
    out << row << line;
  }
  out << (summary.value("gating_passed", false) ? "All gating checks passed.\n"
                                                : "GATING FAILURES: see report.md.\n");
}

}  // namespace walker::report
