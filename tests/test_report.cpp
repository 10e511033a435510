// Tests of the summariser, report and merge (verification/report/report.hpp) on synthetic rows
// built here, whose counts, worst margins and seeds are known by construction.
#include <unistd.h>

#include <algorithm>
#include <boost/test/unit_test.hpp>

#include <sys/stat.h>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <walker/verification/report/report.hpp>
#include <walker/verification/suite/plan.hpp>

namespace fs = std::filesystem;
using walker::report::Json;
using walker::report::ReportError;
namespace rep = walker::report;

namespace {

// -----------------------------------------------------------------------------------------
// Synthetic rows

/// A check as the runner writes it.
Json check(double margin, bool gating) {
  return Json{{"pass", margin >= 0}, {"margin", margin}, {"worst", 1e-9 * (1 - margin)},
              {"tol", 1e-9},         {"t_worst", 0.5},   {"gating", gating}};
}

/// The GAS check and its analysis, as the runner writes them.
Json gasCheck(bool converged) {
  return Json{{"pass", converged}, {"margin", converged ? 1.0 : -1.0}, {"worst", 1e-3},
              {"tol", 0.02}, {"t_worst", 2.0}, {"gating", false}};
}
Json gasAnalysis(bool converged, double time) {
  return Json{{"converged", converged},
              {"time", converged ? Json(time) : Json(nullptr)},
              {"at_rest", converged},
              {"final_ke", 1e-6},
              {"final_vdot", 0.0},
              {"e_inf_end", 1e-3},
              {"decay_rate", 2.0},
              {"limit_cycle", false},
              {"cycle_amplitude", 0.0},
              {"cycle_frequency", 0.0},
              {"W_rot_rate", 0.0},
              {"cause_kind", converged ? "" : "still moving"},
              {"cause", converged ? "" : "still moving at the end: KE 0.01 J"}};
}

/// What one synthetic trial looks like; defaults: everything passes.
struct Spec {
  long job = 0;
  std::string study = "main", law = "eq22", mode = "continuous", pss = "regularized";
  double eps = 0.01;
  double rate_hz = 0;  ///< 0: null (continuous)
  std::string family = "stance";
  long trial = 0;
  std::uint64_t seed = 0;
  std::string error;  ///< non-empty: an error row
  double physics = 0.9, closure = 0.8, accounted = 0.7, literal = 0.5;
  double deficit = 0;
  double Pi = 0.01, Pi_flight = 0, Pi_budget = 0, W_rot = 0, U_plus = 0;
  bool converged = true;
  double convergence_time = 1.0, V_ratio = 0.1;
  double wall_seconds = 3.0;
};

bool isLyapunov(const std::string& law) {
  return law == "eq8" || law == "eq10" || law == "eq15" || law == "eq27" || law == "eq36";
}

struct Run {
  std::string suite = "ci";
  std::uint64_t master_seed = 1;
  std::string version = "v0.1-test";
  long jobs_total = 0;
};

Json makeRow(const Spec& s, const Run& run) {
  const std::string kind = isLyapunov(s.law) ? "lyapunov" : "passivity";
  Json r{{"job", s.job},
         {"jobs_total", run.jobs_total},
         {"suite", run.suite},
         {"master_seed", std::to_string(run.master_seed)},
         {"version", run.version},
         {"plan", "0123456789abcdef"},
         {"study", s.study},
         {"law", s.law},
         {"mode", s.mode},
         {"pss", s.pss},
         {"eps", s.eps},
         {"rate_hz", s.rate_hz > 0 ? Json(s.rate_hz) : Json(nullptr)},
         {"integrator", "cpodes"},
         {"accuracy", 1e-8},
         {"tier", "ideal"},
         {"gaf", "exact"},
         {"torque_scale", 1.0},
         {"mechanics", "compliant"},
         {"start", "equilibrium"},
         {"kp", nullptr},
         {"kd", nullptr},
         {"gains", "K_P 2.0, K_D 0.05, K_j 0.001, K_F 0.001, K_c 0.001"},
         {"stiffness_scale", 1.0},
         {"transition_velocity", nullptr},
         {"variant", "none"},
         {"experiment", ""},
         {"family", s.family},
         {"trial", s.trial},
         {"seed", std::to_string(s.seed)},
         {"initial", {{"q", {0.1, -0.2}}, {"u", {0.0, 0.3}}, {"base_rpy", {0.0, 0.0, 1.0}},
                      {"lift", 0.0}}},
         {"finding", "literal"},
         {"expect", "none"},
         {"start_residual", 1e-12},
         {"start_feet_loaded", 4},
         {"status", s.error.empty() ? "ok" : "error"}};
  if (!s.error.empty()) r["error"] = s.error;
  r["t_end"] = s.error.empty() ? 2.0 : 0.37;
  r["steps"] = 12345;
  r["integrator_messages"] = 0;
  r["gating_passed"] = s.error.empty() && s.physics >= 0 && s.closure >= 0 && s.accounted >= 0;
  if (!s.error.empty()) return r;
  Json checks{{"physics", check(s.physics, true)}, {"closure", check(s.closure, true)}};
  checks[kind + "_literal"] = check(s.literal, false);
  checks[kind + "_accounted"] = check(s.accounted, true);
  if (kind == "lyapunov") checks["gas"] = gasCheck(s.converged);
  r["checks"] = checks;
  if (kind == "lyapunov") r["gas"] = gasAnalysis(s.converged, s.convergence_time);
  r["literal_deficit"] = s.deficit;
  r["settle"] = 0.05;
  r["literal_deficit_settled"] = s.deficit;
  r["blew_up"] = false;
  r["peak_energy"] = 1.0;
  r["robot_energy"] = 0.88;
  r["peak_tau_pss"] = 12.5;
  r["robustness"] = {{"literal", s.literal},
                     {"accounted", s.accounted},
                     {"gas", kind == "lyapunov" ? Json(s.converged ? 0.5 : -0.5) : Json(nullptr)}};
  r["explain"] = {{"Pi", s.Pi},           {"Pi_flight", s.Pi_flight}, {"Pi_partial", 0.0},
                  {"Pi_budget", s.Pi_budget},
                  {"Pi_eps", nullptr},    {"Pi_hold", nullptr},       {"W_rot", s.W_rot},
                  {"U_plus", s.U_plus},   {"flight", s.Pi_flight > 0}, {"fell", false}};
  r["final"] = {{"e_inf", 1e-3},
                {"u_norm", 1e-2},
                {"V0", 1.0},
                {"VT", s.V_ratio},
                {"V_ratio", s.V_ratio},
                {"convergence_time", s.converged ? Json(s.convergence_time) : Json(nullptr)},
                {"trunk_height", 0.07}};
  Json ledger = Json::object();
  for (const auto& t : walker::host::kLedgerTerms) ledger[t.name] = 0.0;
  ledger["W_act"] = 1.0, ledger["W_c"] = 0.5, ledger["W_rel"] = 0.2, ledger["W_rot"] = s.W_rot;
  ledger["D_j"] = 0.3, ledger["Pi"] = s.Pi, ledger["U_plus"] = s.U_plus;
  r["ledger"] = ledger;
  return r;
}

/// The row's line as the runner writes it: the JSON text with its checksum as last key.
std::string line(const Json& r) {
  std::string text = r.dump();
  text.pop_back();
  return text + ",\"checksum\":\"" + walker::verify::checksum(text + "}") + "\"}";
}

/// Seeds that need all 64 bits, distinct per job.
std::uint64_t seedOf(long job) {
  return 0xF000000000000000ull + 977ull * static_cast<std::uint64_t>(job);
}

/// The reference set:
///   jobs 0-2  eq22 stance: 0 passes, 1 fails closure (margin -0.5, gating), 2 errors;
///   jobs 3-5  eq27 stance: literal (30) fails in all three, worst deficit 1.2 J (job 4),
///             explained by W_rot = 1.1 J; GAS converges in 2 of 3 (times 0.5, 1.5 s);
///   jobs 6-13 eq22 ε study, 4 settings × 2 trials: deficit 1, 0.4, 0.1, 0.05 (tends to 0);
///   jobs 14-21 eq27 ε study: deficit 1, 0.9, 0.95, 0.92, W_rot 0.9 at the finest;
///   jobs 22-27 eq22 rate study, 1/4/16 kHz: deficit 3.9, 0.3, 0.12 (tends to 0).
std::vector<Spec> referenceSpecs() {
  std::vector<Spec> v;
  auto add = [&](Spec s) {
    s.job = static_cast<long>(v.size());
    s.seed = seedOf(s.job);
    v.push_back(s);
  };
  for (int k = 0; k < 3; ++k) {
    Spec s;
    s.trial = k;
    s.physics = 0.9 - 0.1 * k;
    if (k == 1) s.closure = -0.5;
    if (k == 2) s.error = "integrator failed at t = 0.37 s: step size 6e-13";
    add(s);
  }
  const double deficits[] = {0.8, 1.2, 0.5};
  const double wrots[] = {0.7, 1.1, 0.45};
  for (int k = 0; k < 3; ++k) {
    Spec s;
    s.law = "eq27";
    s.trial = k;
    s.literal = -3.0 - k;
    s.deficit = deficits[k];
    s.W_rot = wrots[k];
    s.Pi = 0.1;
    s.converged = k != 2;
    s.convergence_time = k == 0 ? 0.5 : 1.5;
    s.V_ratio = 0.2 + 0.3 * k;  // worst (largest): trial 2, 0.8
    add(s);
  }
  const double eps[] = {0.1, 0.03, 0.01, 0.003};
  const double d22[] = {1.0, 0.4, 0.1, 0.05};
  const double d27[] = {1.0, 0.9, 0.95, 0.92};
  for (int law = 0; law < 2; ++law)
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 2; ++k) {
        Spec s;
        s.study = "eps";
        s.law = law == 0 ? "eq22" : "eq27";
        s.eps = eps[i];
        s.trial = k;
        // Two trials per setting around the intended mean.
        const double d = (law == 0 ? d22 : d27)[i] * (k == 0 ? 0.9 : 1.1);
        s.deficit = d;
        s.literal = d > 0 ? -1 : 1;
        s.Pi = law == 0 ? d : 0.02;
        s.W_rot = law == 0 ? 0.0 : 0.9 * (k == 0 ? 0.9 : 1.1);
        add(s);
      }
  const double rates[] = {1000, 4000, 16000};
  const double drate[] = {3.9, 0.3, 0.12};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 2; ++k) {
      Spec s;
      s.study = "rate";
      s.mode = "sampled";
      s.pss = "paper";
      s.rate_hz = rates[i];
      s.trial = k;
      s.deficit = drate[i];
      s.literal = -1;
      s.Pi = drate[i];
      add(s);
    }
  return v;
}

std::vector<Json> makeRows(const std::vector<Spec>& specs, Run run) {
  run.jobs_total = static_cast<long>(specs.size());
  std::vector<Json> rows;
  for (const auto& s : specs) rows.push_back(makeRow(s, run));
  return rows;
}

// -----------------------------------------------------------------------------------------
// Files

/// A fresh directory under the system temp dir, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("walker_test_report_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path operator/(const std::string& s) const { return path / s; }
};

/// The plan of a run whose jobs are `all` (jobs 0..n-1 in any order), as the runner would
/// write it; nullopt when `all` is no such set or a row of it does not parse.
std::optional<walker::verify::Plan> planOf(std::vector<Json> all) {
  std::sort(all.begin(), all.end(),
            [](const Json& a, const Json& b) { return a["job"].get<long>() < b["job"].get<long>(); });
  walker::verify::Plan plan;
  try {
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i]["job"].get<long>() != static_cast<long>(i)) return std::nullopt;
      const auto row = walker::verify::parseRow(line(all[i]), "plan:" + std::to_string(i));
      plan.suite = row.suite;
      plan.master_seed = row.master_seed;
      plan.jobs.push_back(walker::verify::planEntry(row));
    }
  } catch (const ReportError&) {
    return std::nullopt;
  }
  plan.morphology = "arachnid";
  plan.morphology_digest = "00000000000000aa";
  plan.digest = plan.computeDigest();
  return plan;
}

/// Writes DIR/trials.jsonl and, when `all` (default: the rows) makes a plan, DIR/plan.json
/// with the rows carrying its digest.
void writeRows(const fs::path& dir, std::vector<Json> rows, const std::vector<Json>& all = {},
               int shard = 0, int shards = 1) {
  fs::create_directories(dir);
  if (auto plan = planOf(all.empty() ? rows : all)) {
    plan->shard = shard;
    plan->shards = shards;
    for (Json& r : rows) r["plan"] = plan->digest;
    walker::verify::writePlan(*plan, dir / "plan.json");
  }
  std::ofstream out(dir / "trials.jsonl");
  for (const auto& r : rows) out << line(r) << "\n";
}

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<rep::TrialRow> parseAll(const std::vector<Json>& rows) {
  std::vector<rep::TrialRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i)
    out.push_back(walker::verify::parseRow(line(rows[i]), "mem:" + std::to_string(i + 1)));
  return out;
}

rep::ReportOptions noPlots() {
  rep::ReportOptions o;
  o.plots = false;
  return o;
}

/// The main group of `law`.
const Json& group(const Json& summary, const std::string& law) {
  for (const auto& g : summary["groups"])
    if (g["law"] == law) return g;
  BOOST_FAIL("no group for " << law);
  static Json none;
  return none;
}

const Json& study(const Json& summary, const std::string& law, const std::string& kind) {
  for (const auto& s : summary["studies"])
    if (s["law"] == law && s["study"] == kind) return s;
  BOOST_FAIL("no " << kind << " study for " << law);
  static Json none;
  return none;
}

/// The message of the ReportError f throws (fails if it throws none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ReportError& e) {
    return e.what();
  }
  BOOST_FAIL("no ReportError thrown");
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

// =========================================================================================
// Summary

BOOST_AUTO_TEST_CASE(summary_counts_worst_margins_and_seeds) {
  const Json s = rep::summarise(parseAll(makeRows(referenceSpecs(), Run{})));
  BOOST_TEST(s["suite"] == "ci");
  BOOST_TEST(s["master_seed"] == "1");
  BOOST_TEST(s["version"] == "v0.1-test");
  BOOST_TEST(s["integrator"] == "cpodes");
  BOOST_TEST(s["accuracy"].get<double>() == 1e-8);
  BOOST_TEST(s["complete"].get<bool>());
  BOOST_TEST(s["groups"].size() == 2u);

  const Json& g22 = group(s, "eq22");
  BOOST_TEST(g22["trials"].get<int>() == 3);
  BOOST_TEST(g22["ok"].get<int>() == 2);
  BOOST_REQUIRE_EQUAL(g22["errors"].size(), 1u);
  BOOST_TEST(g22["errors"][0]["seed"] == std::to_string(seedOf(2)));
  BOOST_TEST(g22["errors"][0]["trial"].get<int>() == 2);
  BOOST_TEST(contains(g22["errors"][0]["reason"].get<std::string>(), "integrator failed"));
  const Json& closure = g22["checks"]["closure"];
  BOOST_TEST(closure["run"].get<int>() == 2);
  BOOST_TEST(closure["passed"].get<int>() == 1);
  BOOST_TEST(closure["worst_margin"].get<double>() == -0.5);
  BOOST_TEST(closure["worst"]["seed"] == std::to_string(seedOf(1)));
  BOOST_TEST(closure["worst"]["trial"].get<int>() == 1);
  BOOST_TEST(closure["gating"].get<bool>());
  const Json& physics = g22["checks"]["physics"];
  BOOST_TEST(physics["passed"].get<int>() == 2);
  BOOST_TEST(physics["worst_margin"].get<double>() == 0.8, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(physics["worst"]["seed"] == std::to_string(seedOf(1)));
  BOOST_TEST(!g22["checks"]["passivity_literal"]["gating"].get<bool>());
  BOOST_TEST(g22["literal"]["held_fraction"].get<double>() == 1.0);
  BOOST_TEST(g22["literal"]["equation"].get<int>() == 24);

  const Json& g27 = group(s, "eq27");
  BOOST_TEST(g27["trials"].get<int>() == 3);
  BOOST_TEST(g27["errors"].empty());
  const Json& lit = g27["literal"];
  BOOST_TEST(lit["check"] == "lyapunov_literal");
  BOOST_TEST(lit["equation"].get<int>() == 30);
  BOOST_TEST(lit["held"].get<int>() == 0);
  BOOST_TEST(lit["held_fraction"].get<double>() == 0.0);
  BOOST_TEST(lit["worst"]["seed"] == std::to_string(seedOf(4)));
  BOOST_TEST(lit["worst"]["deficit"].get<double>() == 1.2);
  BOOST_TEST(lit["worst"]["explained_by"] == "W_rot");
  BOOST_TEST(g27["checks"]["lyapunov_literal"]["worst_margin"].get<double>() == -5.0);
  BOOST_TEST(g27["checks"]["lyapunov_literal"]["worst"]["trial"].get<int>() == 2);
  BOOST_TEST(g27["gas"]["run"].get<int>() == 3);
  BOOST_TEST(g27["gas"]["converged"].get<int>() == 2);
  BOOST_TEST(g27["gas"]["converged_fraction"].get<double>() == 2.0 / 3.0,
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(g27["gas"]["median_time"].get<double>() == 1.0);
  BOOST_TEST(g27["worst_V_ratio"]["value"].get<double>() == 0.8,
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(g27["worst_V_ratio"]["seed"] == std::to_string(seedOf(5)));
}

BOOST_AUTO_TEST_CASE(summary_does_not_depend_on_row_order) {
  auto rows = makeRows(referenceSpecs(), Run{});
  const Json a = rep::summarise(parseAll(rows));
  std::mt19937 rng(7);
  std::shuffle(rows.begin(), rows.end(), rng);
  BOOST_TEST(rep::summarise(parseAll(rows)).dump() == a.dump());
}

BOOST_AUTO_TEST_CASE(gating_fails_on_a_gating_check_and_on_an_error_row) {
  // Reference: job 1's closure fails (gating), job 2 errored.
  const Json s = rep::summarise(parseAll(makeRows(referenceSpecs(), Run{})));
  BOOST_TEST(!s["gating_passed"].get<bool>());
  BOOST_TEST(s["errors"].get<int>() == 1);
  BOOST_REQUIRE_EQUAL(s["gating_failures"].size(), 2u);
  BOOST_TEST(s["gating_failures"][0]["job"].get<int>() == 1);
  BOOST_TEST(s["gating_failures"][0]["check"] == "closure");
  BOOST_TEST(s["gating_failures"][0]["margin"].get<double>() == -0.5);
  BOOST_TEST(s["gating_failures"][1]["job"].get<int>() == 2);
  BOOST_TEST(s["gating_failures"][1]["check"].is_null());
  BOOST_TEST(contains(s["gating_failures"][1]["error"].get<std::string>(), "integrator failed"));
  // The literal failures of eq27 do not gate (gating false in their rows).

  // Without the failing check and the error row: passed, so the verdict can pass.
  auto specs = referenceSpecs();
  specs[1].closure = 0.1;
  specs[2].error.clear();
  const Json clean = rep::summarise(parseAll(makeRows(specs, Run{})));
  BOOST_TEST(clean["gating_passed"].get<bool>());
  BOOST_TEST(clean["gating_failures"].empty());

  // An error row alone fails it.
  specs[2].error = "non-finite state";
  const Json only_error = rep::summarise(parseAll(makeRows(specs, Run{})));
  BOOST_TEST(!only_error["gating_passed"].get<bool>());
  BOOST_TEST(only_error["gating_failures"].size() == 1u);

  // No rows: nothing was verified, so nothing passed.
  BOOST_TEST(!rep::summarise({})["gating_passed"].get<bool>());

  // A gating literal check (where the suite expects it) that fails does gate.
  specs[2].error.clear();
  auto rows = makeRows(specs, Run{});
  rows[3]["checks"]["lyapunov_literal"]["gating"] = true;
  const Json gated = rep::summarise(parseAll(rows));
  BOOST_TEST(!gated["gating_passed"].get<bool>());
  BOOST_TEST(gated["gating_failures"][0]["check"] == "lyapunov_literal");
}

// =========================================================================================
// Convergence trends

// The terminal table shows every failing row, the convergence studies' included, and a
// failed energy balance or closure that missed its tolerance by a little prints the
// accuracy that would have given margin.
BOOST_AUTO_TEST_CASE(table_shows_every_failing_row_and_the_accuracy_to_rerun_with) {
  std::vector<Spec> specs = referenceSpecs();
  BOOST_TEST_REQUIRE(specs[6].study == "eps");
  specs[6].closure = -0.23;  // an ε-study row: 1.23e-9 J against 1e-9 J at accuracy 1e-8
  const Json s = rep::summarise(parseAll(makeRows(specs, Run{})));
  std::ostringstream table;
  rep::printSummaryTable(s, table);
  const std::string t = table.str();
  BOOST_TEST(contains(t, "failing rows (3):"), t);
  BOOST_TEST(contains(t, "  job 1 main eq22 stance trial 1 seed " + std::to_string(seedOf(1)) +
                             ": closure margin -0.5: closure missed its tolerance by 50 % "
                             "(1.5e-09 J against 1e-09 J at accuracy 1e-08): rerun with "
                             "accuracy 1e-09 (the suite's run \"accuracy\")"),
             t);
  BOOST_TEST(contains(t, "  job 2 main eq22 stance trial 2 seed " + std::to_string(seedOf(2)) +
                             ": ERROR integrator failed"),
             t);
  BOOST_TEST(contains(t, "  job 6 eps eq22 stance trial 0 seed " + std::to_string(seedOf(6)) +
                             ": closure margin -0.23: closure missed its tolerance by 23 % "
                             "(1.23e-09 J against 1e-09 J at accuracy 1e-08): rerun with "
                             "accuracy 1e-09 (the suite's convergence \"eps_accuracy\")"),
             t);
  // The studies' settings, with the failing one counted.
  BOOST_TEST(contains(t, "convergence study  law   setting"), t);
  BOOST_TEST(contains(t, "eps (continuous)   eq22  eps 0.1             2      0             1      0/2"), t);
  BOOST_TEST(contains(t, "GATING FAILURES"), t);
  BOOST_TEST(contains(t, "\ngains: K_P 2.0, K_D 0.05, K_j 0.001, K_F 0.001, K_c 0.001\n"), t);
  const Json& f = s["gating_failures"];
  BOOST_TEST(std::any_of(f.begin(), f.end(), [](const Json& x) {
    return x.value("job", -1L) == 6 && x.contains("hint") && x["worst"].get<double>() == 1.23e-9;
  }));

  // Rows of other gains: every set listed, under "mixed".
  std::vector<Json> rows = makeRows(specs, Run{});
  rows[3]["gains"] = "K_P 3.0, K_D 0.05, K_j 0.001, K_F 0.001, K_c 0.001";
  std::ostringstream mixed;
  rep::printSummaryTable(rep::summarise(parseAll(rows)), mixed);
  BOOST_TEST(contains(mixed.str(), "gains (mixed: a configuration's kp/kd replaces K_P/K_D):\n"
                                   "  K_P 2.0, K_D 0.05, K_j 0.001, K_F 0.001, K_c 0.001\n"
                                   "  K_P 3.0, K_D 0.05,"),
             mixed.str());

  // The hint: only for the energy balances, only on a failure, and not when the miss is
  // too large for the accuracy to explain.
  BOOST_TEST(rep::accuracyHint("closure", 1.23e-5, 1e-5, 1e-6, "main") ==
             "closure missed its tolerance by 23 % (1.23e-05 J against 1e-05 J at accuracy "
             "1e-06): rerun with accuracy 1e-07 (the suite's run \"accuracy\")");
  BOOST_TEST(contains(rep::accuracyHint("physics", 9e-6, 1e-6, 1e-6, "rate"),
                      "by 800 % (9e-06 J against 1e-06 J at accuracy 1e-06): rerun with accuracy "
                      "1e-07 (the suite's convergence \"rate_accuracy\")"));
  BOOST_TEST(contains(rep::accuracyHint("physics", 2e-6, 1e-6, 1e-6, "experiment"),
                      "rerun with accuracy 1e-07 (the experiment's run \"accuracy\")"));
  BOOST_TEST(contains(rep::accuracyHint("closure", 1.5e-5, 1e-5, 1e-6, "simulate"),
                      "rerun with accuracy 1e-07 (walker simulate --accuracy)"));
  BOOST_TEST(rep::accuracyHint("closure", 5e-4, 1e-5, 1e-6, "main") ==
             "closure missed its tolerance by a factor 50 (0.0005 J against 1e-05 J): too much "
             "for the accuracy (1e-06) to explain: a law, ledger or set-up error");
  BOOST_TEST(rep::accuracyHint("closure", 0.5e-5, 1e-5, 1e-6, "main").empty());
  BOOST_TEST(rep::accuracyHint("replay", 1.23e-5, 1e-5, 1e-6, "main").empty());
  BOOST_TEST(rep::accuracyHint("closure", NAN, 1e-5, 1e-6, "main").empty());
}

BOOST_AUTO_TEST_CASE(trend_words) {
  using K = rep::Trend::Kind;
  const auto falling = rep::classifyTrend({1.0, 0.4, 0.1, 0.05}, 0.05, 0.0, true);
  BOOST_TEST(falling.words == "tends to zero");
  BOOST_TEST((falling.kind == K::tends_to_zero));
  // Monotone but not below 10 %.
  const auto slow = rep::classifyTrend({1.0, 0.5, 0.2}, 0.2, 0.01, true);
  BOOST_TEST((slow.kind == K::does_not_tend_to_zero));
  BOOST_TEST(contains(slow.words, "does not tend to zero: dominated by \xCE\xA0"), slow.words);
  // Small at the end but rising on the way.
  const auto bumpy = rep::classifyTrend({1.0, 0.01, 0.05}, 0.01, 0.04, true);
  BOOST_TEST((bumpy.kind == K::does_not_tend_to_zero));
  BOOST_TEST(bumpy.dominant == "W_rot");
  BOOST_TEST(contains(bumpy.words, "does not tend to zero: dominated by W_rot"), bumpy.words);
  // W_rot is not named for a law whose literal claim does not involve it.
  const auto no_rot = rep::classifyTrend({1.0, 0.9}, 0.01, 5.0, false);
  BOOST_TEST(no_rot.dominant == "Pi");
  BOOST_TEST((rep::classifyTrend({0, 0, 0}, 0, 0, true).kind == K::zero));
  BOOST_TEST((rep::classifyTrend({0.3}, 0, 0, true).kind == K::undetermined));
}

BOOST_AUTO_TEST_CASE(studies_in_the_summary) {
  const Json s = rep::summarise(parseAll(makeRows(referenceSpecs(), Run{})));
  BOOST_TEST(s["studies"].size() == 3u);
  const Json& e22 = study(s, "eq22", "eps");
  BOOST_REQUIRE_EQUAL(e22["points"].size(), 4u);
  // Coarse to fine: ε falling.
  BOOST_TEST(e22["points"][0]["eps"].get<double>() == 0.1);
  BOOST_TEST(e22["points"][3]["eps"].get<double>() == 0.003);
  BOOST_TEST(e22["points"][1]["trials"].get<int>() == 2);
  BOOST_TEST(e22["points"][1]["mean_literal_deficit"].get<double>() == 0.4,
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(e22["trend"]["kind"] == "tends_to_zero");
  BOOST_TEST(e22["trend"]["words"] == "tends to zero");

  const Json& e27 = study(s, "eq27", "eps");
  BOOST_TEST(e27["trend"]["kind"] == "does_not_tend_to_zero");
  BOOST_TEST(e27["trend"]["dominant"] == "W_rot");
  BOOST_TEST(e27["points"][3]["mean_W_rot"].get<double>() == 0.9,
             boost::test_tools::tolerance(1e-12));

  const Json& r22 = study(s, "eq22", "rate");
  // Coarse to fine: rate rising.
  BOOST_TEST(r22["points"][0]["rate_hz"].get<double>() == 1000);
  BOOST_TEST(r22["points"][2]["rate_hz"].get<double>() == 16000);
  BOOST_TEST(r22["trend"]["words"] == "tends to zero");
}

// =========================================================================================
// Reading

BOOST_AUTO_TEST_CASE(malformed_rows_name_file_line_and_key) {
  TempDir tmp;
  auto rows = makeRows(referenceSpecs(), Run{});
  {
    fs::create_directories(tmp / "bad");
    std::ofstream out(tmp / "bad" / "trials.jsonl");
    out << line(rows[0]) << "\n\n"
        << line(rows[1]) << "\n{\"job\": 2, \"law\": \n"
        << line(rows[3]) << "\n";
  }
  const std::string msg = errorOf([&] { rep::readTrials(tmp / "bad"); });
  BOOST_TEST(contains(msg, (tmp / "bad" / "trials.jsonl").string() + ":4: no \"checksum\""), msg);
  // Malformed JSON whose checksum matches its text is still refused as malformed.
  {
    const std::string text = "{\"job\": 2, \"law\": ";
    std::ofstream out(tmp / "bad" / "trials.jsonl");
    out << text << ",\"checksum\":\"" << walker::verify::checksum(text + "}") << "\"}\n";
  }
  BOOST_TEST(contains(errorOf([&] { rep::readTrials(tmp / "bad"); }), ":1: malformed JSON"));

  // A row whose content was edited after it was written: its checksum no longer matches.
  {
    std::string edited = line(rows[1]);
    edited.replace(edited.find("\"trial\":1"), 9, "\"trial\":7");
    std::ofstream out(tmp / "bad" / "trials.jsonl");
    out << line(rows[0]) << "\n" << edited << "\n";
  }
  const std::string edit_msg = errorOf([&] { rep::readTrials(tmp / "bad"); });
  BOOST_TEST(contains(edit_msg, "trials.jsonl:2: checksum"), edit_msg);
  BOOST_TEST(contains(edit_msg, "edited or corrupted"), edit_msg);

  rows[1]["checks"]["closure"]["margin"] = "large";
  writeRows(tmp / "key", rows);
  const std::string key_msg = errorOf([&] { rep::readTrials(tmp / "key"); });
  BOOST_TEST(contains(key_msg, "trials.jsonl:2: key \"checks.closure.margin\": expected a number"),
             key_msg);

  rows = makeRows(referenceSpecs(), Run{});
  rows[0].erase("suite");
  writeRows(tmp / "missing", rows);
  BOOST_TEST(contains(errorOf([&] { rep::readTrials(tmp / "missing"); }),
                      "trials.jsonl:1: missing key \"suite\""));

  // The runner's contract pass iff margin >= 0.
  rows = makeRows(referenceSpecs(), Run{});
  rows[0]["checks"]["physics"]["pass"] = false;
  writeRows(tmp / "contract", rows);
  BOOST_TEST(contains(errorOf([&] { rep::readTrials(tmp / "contract"); }), "pass iff margin >= 0"));

  BOOST_TEST(
      contains(errorOf([&] { rep::readTrials(tmp / "nowhere"); }), "no trials.jsonl (is this a run directory?)"));
  // A FIFO or a device behind a run file is refused at once, not waited on or read for ever.
  fs::create_directories(tmp / "fifo");
  BOOST_TEST_REQUIRE(::mkfifo((tmp / "fifo" / "trials.jsonl").c_str(), 0600) == 0);
  BOOST_TEST(contains(errorOf([&] { rep::readTrials(tmp / "fifo"); }), "it is a FIFO (named pipe)"));
  writeRows(tmp / "zero", makeRows(referenceSpecs(), Run{}));
  fs::create_symlink("/dev/zero", tmp / "zero" / "timing.jsonl");
  BOOST_TEST(contains(errorOf([&] { rep::readTrials(tmp / "zero"); }),
                      "timing.jsonl: it is a character device, not a regular file"));

  // Seeds use all 64 bits.
  const auto parsed = walker::verify::parseRow(line(makeRows(referenceSpecs(), Run{})[5]), "x:1");
  BOOST_TEST(parsed.seed == seedOf(5));
}

// =========================================================================================
// Merge

BOOST_AUTO_TEST_CASE(merge_refuses_a_duplicate_job) {
  TempDir tmp;
  const auto rows = makeRows(referenceSpecs(), Run{});
  writeRows(tmp / "a", rows);
  writeRows(tmp / "b", {rows[3]}, rows);
  const std::string msg = errorOf([&] {
    rep::mergeShards({tmp / "a", tmp / "b"}, tmp / "out", {}, noPlots());
  });
  BOOST_TEST(contains(msg, "job 3 in "), msg);
  BOOST_TEST(contains(msg, (tmp / "a" / "trials.jsonl").string() + ":4"), msg);
  BOOST_TEST(contains(msg, (tmp / "b" / "trials.jsonl").string() + ":1"), msg);
  BOOST_TEST(contains(msg, "agree apart from timing"), msg);
  BOOST_TEST(!fs::exists(tmp / "out" / "trials.jsonl"));
}

BOOST_AUTO_TEST_CASE(merge_refuses_gaps) {
  TempDir tmp;
  auto rows = makeRows(referenceSpecs(), Run{});
  const std::size_t total = rows.size();
  rows.erase(rows.begin() + 7);
  rows.erase(rows.begin() + 4);
  writeRows(tmp / "a", rows, makeRows(referenceSpecs(), Run{}));
  const std::string msg =
      errorOf([&] { rep::mergeShards({tmp / "a"}, tmp / "out", {}, noPlots()); });
  BOOST_TEST(contains(msg, "2 of " + std::to_string(total) + " jobs missing (job 4, 7)"), msg);
}

BOOST_AUTO_TEST_CASE(merge_refuses_mixed_runs_and_by_default_mixed_versions) {
  TempDir tmp;
  const auto specs = referenceSpecs();
  std::vector<Spec> even, odd;
  for (const auto& s : specs) (s.job % 2 ? odd : even).push_back(s);
  Run other_suite;
  other_suite.suite = "full";
  Run other_seed;
  other_seed.master_seed = 2;
  Run other_version;
  other_version.version = "v0.2-test";
  auto shard = [&](const std::vector<Spec>& part, Run run) {
    run.jobs_total = static_cast<long>(specs.size());
    std::vector<Json> rows;
    for (const auto& s : part) rows.push_back(makeRow(s, run));
    return rows;
  };
  writeRows(tmp / "even", shard(even, Run{}), makeRows(specs, Run{}), 0, 2);
  writeRows(tmp / "odd_suite", shard(odd, other_suite), makeRows(specs, other_suite), 1, 2);
  writeRows(tmp / "odd_seed", shard(odd, other_seed), makeRows(specs, other_seed), 1, 2);
  writeRows(tmp / "odd_version", shard(odd, other_version), makeRows(specs, other_version), 1, 2);
  // Each row is checked against the first shard's plan, naming the shard, its file and line.
  const std::string suite_msg = errorOf([&] {
    rep::mergeShards({tmp / "even", tmp / "odd_suite"}, tmp / "out", {}, noPlots());
  });
  BOOST_TEST(contains(suite_msg, "shard 1/2 (" + (tmp / "odd_suite" / "trials.jsonl").string() +
                                     ") row 1: suite full, but the plan's is ci"),
             suite_msg);
  BOOST_TEST(contains(suite_msg, "the shards' plans differ"), suite_msg);
  BOOST_TEST(
      contains(errorOf([&] {
                 rep::mergeShards({tmp / "even", tmp / "odd_seed"}, tmp / "out", {}, noPlots());
               }),
               "master seed 2, but the plan's is 1"));
  const std::string version_msg = errorOf([&] {
    rep::mergeShards({tmp / "even", tmp / "odd_version"}, tmp / "out", {}, noPlots());
  });
  BOOST_TEST(contains(version_msg, "--allow-version-mismatch"), version_msg);

  rep::MergeOptions allow;
  allow.allow_version_mismatch = true;
  const auto r =
      rep::mergeShards({tmp / "even", tmp / "odd_version"}, tmp / "out", allow, noPlots());
  BOOST_TEST(r.warnings.size() == 1u);
  BOOST_TEST(r.summary["version"] == "mixed");
  BOOST_TEST(r.summary["versions"].size() == 2u);
  BOOST_TEST(contains(readFile(tmp / "out" / "report.md"), "versions differ"));

  BOOST_TEST(contains(errorOf([&] {
                        rep::mergeShards({tmp / "even", tmp / "even"}, tmp / "out", {}, noPlots());
                      }),
                      "is given twice"));
  // OUT may not be a shard directory.
  BOOST_TEST(
      contains(errorOf([&] { rep::mergeShards({tmp / "even"}, tmp / "even", {}, noPlots()); }),
               "is one of the shard directories"));
}

/// `text` (a row's JSON, its checksum key removed) signed as the runner signs a row.
std::string resign(std::string text) {
  const auto at = text.rfind(",\"checksum\"");
  if (at != std::string::npos) text = text.substr(0, at) + "}";
  text.pop_back();
  return text + ",\"checksum\":\"" + walker::verify::checksum(text + "}") + "\"}";
}

// Rows re-signed after an edit pass the checksum (anyone can recompute it) but not the
// plan: each kind of forgery is refused, naming the shard, the line and the first mismatch.
BOOST_AUTO_TEST_CASE(merge_refuses_rows_that_are_not_the_plans_jobs) {
  TempDir tmp;
  const auto rows = makeRows(referenceSpecs(), Run{});
  writeRows(tmp / "run", rows);
  BOOST_TEST_REQUIRE(fs::exists(tmp / "run" / "plan.json"));
  rep::mergeShards({tmp / "run"}, tmp / "ok", {}, noPlots());  // the unforged run merges
  BOOST_TEST(fs::exists(tmp / "ok" / "plan.json"));
  const std::string text = readFile(tmp / "run" / "trials.jsonl");
  const std::string first = text.substr(0, text.find('\n'));
  const std::string rest = text.substr(text.find('\n'));
  auto edited = [&](const std::function<void(Json&)>& edit) {
    Json j = Json::parse(first);
    j.erase("checksum");
    edit(j);
    return resign(j.dump());
  };
  struct Forgery {
    std::string name, row, expected;
  };
  const std::vector<Forgery> forgeries{
      {"law", edited([](Json& j) { j["law"] = "pd"; }),
       "row 1: law pd, but the plan's job 0 is law eq22"},
      {"study", edited([](Json& j) { j["study"] = "eps"; }),
       "row 1: study eps, but the plan's job 0 is study main"},
      {"seed", edited([](Json& j) { j["seed"] = "12345"; }),
       "row 1: seed 12345, but the plan's job 0 is seed " + std::to_string(seedOf(0))},
      {"trial", edited([](Json& j) { j["trial"] = 5; }),
       "row 1: trial 5, but the plan's job 0 is trial 0"},
      {"integrator", edited([](Json& j) { j["integrator"] = "rk-merson-fixed"; }),
       "row 1: integrator rk-merson-fixed, but the plan's job 0 is integrator cpodes"},
      {"accuracy", edited([](Json& j) { j["accuracy"] = 1.0; }),
       "row 1: accuracy 1.0, but the plan's job 0 is accuracy 1e-08"},
      {"job", edited([](Json& j) { j["job"] = 9999; }), ":1: key \"job\": expected an integer in"},
      {"plan", edited([](Json& j) { j["plan"] = "00000000000000ff"; }),
       "row 1: plan 00000000000000ff, but the plan's digest is "},
      {"unknown key", edited([](Json& j) { j["bogus"] = 1; }),
       ":1: key \"bogus\" is not one the runner writes here"},
      {"unknown nested key", edited([](Json& j) { j["final"]["extra"] = 0.5; }),
       ":1: key \"final.extra\" is not one the runner writes here"},
      {"key of another kind of row", edited([](Json& j) { j["isolates"] = "x"; }),
       ":1: key \"isolates\" is not one the runner writes here"},
      {"duplicate key", resign("{\"law\":\"eq25\"," + first.substr(1)),
       ":1: /law: found <a second \"law\">"},
  };
  for (const Forgery& f : forgeries) {
    std::ofstream(tmp / "run" / "trials.jsonl", std::ios::trunc) << f.row << rest;
    const std::string msg =
        errorOf([&] { rep::mergeShards({tmp / "run"}, tmp / "out", {}, noPlots()); });
    BOOST_TEST(contains(msg, f.expected), f.name << ": " << msg);
    BOOST_TEST(!fs::exists(tmp / "out" / "trials.jsonl"), f.name);
  }
  // A row in the wrong shard, and a plan file edited after it was written.
  std::vector<Json> odd;
  for (const auto& r : rows)
    if (r["job"].get<long>() % 2) odd.push_back(r);
  odd.push_back(rows[0]);
  writeRows(tmp / "odd", odd, rows, 1, 2);
  BOOST_TEST(contains(errorOf([&] { rep::mergeShards({tmp / "odd"}, tmp / "out", {}, noPlots()); }),
                      "row " + std::to_string(odd.size()) +
                          ": job 0, but shard 1/2 runs the jobs k with k mod 2 = 1"));
  std::string plan = readFile(tmp / "run" / "plan.json");
  plan.replace(plan.find("\"eq22\""), 6, "\"eq25\"");
  std::ofstream(tmp / "run" / "plan.json", std::ios::trunc) << plan;
  BOOST_TEST(contains(errorOf([&] { rep::mergeShards({tmp / "run"}, tmp / "out", {}, noPlots()); }),
                      "plan.json: plan digest"));
}

BOOST_AUTO_TEST_CASE(merging_even_and_odd_shards_equals_the_unsharded_set) {
  TempDir tmp;
  auto rows = makeRows(referenceSpecs(), Run{});
  // Rows appear in completion order, not job order.
  std::mt19937 rng(11);
  std::shuffle(rows.begin(), rows.end(), rng);
  std::vector<Json> even, odd;
  for (const auto& r : rows) (r["job"].get<long>() % 2 ? odd : even).push_back(r);
  writeRows(tmp / "all", rows);
  writeRows(tmp / "even", even, rows, 0, 2);
  writeRows(tmp / "odd", odd, rows, 1, 2);
  const auto whole = rep::mergeShards({tmp / "all"}, tmp / "out_all", {}, noPlots());
  const auto parts =
      rep::mergeShards({tmp / "odd", tmp / "even"}, tmp / "out_parts", {}, noPlots());
  BOOST_TEST(whole.rows == rows.size());
  BOOST_TEST(parts.rows == rows.size());
  const std::string jsonl = readFile(tmp / "out_all" / "trials.jsonl");
  BOOST_TEST(jsonl == readFile(tmp / "out_parts" / "trials.jsonl"));
  BOOST_TEST(readFile(tmp / "out_all" / "summary.json") ==
             readFile(tmp / "out_parts" / "summary.json"));
  // Sorted by job, and each line is the row as written.
  std::istringstream lines(jsonl);
  long expect = 0;
  for (std::string line; std::getline(lines, line); ++expect) {
    const Json j = Json::parse(line);
    BOOST_TEST(j["job"].get<long>() == expect);
  }
  BOOST_TEST(expect == static_cast<long>(rows.size()));
  // A shard on its own may be summarised; it says so.
  const Json shard = rep::writeReport(rep::readTrials(tmp / "even"), tmp / "even", noPlots());
  BOOST_TEST(!shard["complete"].get<bool>());
  BOOST_TEST(contains(readFile(tmp / "even" / "report.md"), "**PARTIAL**"));
  // A duplicate within one directory is refused there too.
  writeRows(tmp / "dup", {rows[0], rows[1], rows[0]});
  BOOST_TEST(contains(
      errorOf([&] { rep::writeReport(rep::readTrials(tmp / "dup"), tmp / "dup", noPlots()); }),
      "duplicate job"));
}

// =========================================================================================
// report.md and plots

BOOST_AUTO_TEST_CASE(report_explains_the_literal_failure_by_W_rot) {
  TempDir tmp;
  writeRows(tmp / "run", makeRows(referenceSpecs(), Run{}));
  rep::writeReport(rep::readTrials(tmp / "run"), tmp / "run", noPlots());
  const std::string md = readFile(tmp / "run" / "report.md");
  BOOST_TEST_MESSAGE(md);
  BOOST_TEST(contains(md, "**Gating: FAILED**"));
  BOOST_TEST(contains(md, "counts as a gating failure"));
  // The explanation line of eq27.
  const std::string line_start =
      "- **eq27** (continuous, regularized, \xCE\xB5 = 0.01; stance): literal claim (30)";
  const auto at = md.find(line_start);
  BOOST_REQUIRE(at != std::string::npos);
  const std::string line = md.substr(at, md.find('\n', at) - at);
  BOOST_TEST(contains(line, "failed in 3/3 trials"), line);
  BOOST_TEST(contains(line, "seed " + std::to_string(seedOf(4))), line);
  BOOST_TEST(contains(line, "deficit 1.2 J, explained by W_rot = 1.1 J (base-rotation residual)"),
             line);
  BOOST_TEST(contains(line, "\xCE\xA0 = 0.1 J"), line);
  // eq22's literal claim held: no explanation line for it.
  BOOST_TEST(!contains(md, "- **eq22**"));
  // Trend words and the error row.
  BOOST_TEST(contains(md, "the literal deficit tends to zero."));
  BOOST_TEST(contains(md, "the literal deficit does not tend to zero: dominated by W_rot"));
  BOOST_TEST(contains(md, "integrator failed at t = 0.37 s"));
  BOOST_TEST(contains(md, std::to_string(seedOf(2))));
  BOOST_TEST(contains(md, "Plots were not requested."));
  // Robustness: eq27's worst literal -5 and GAS -0.5 in job 5; eq22's closure failure (job
  // 1) kept out of the worst, its error row (job 2) not a trial with checks.
  BOOST_TEST(contains(md, "## Robustness"));
  const std::string s5 = " (job 5, seed " + std::to_string(seedOf(5)) + ")";
  BOOST_TEST(contains(md, "| eq27 | stance | continuous | 3 | 0 | -5" + s5), md);
  BOOST_TEST(contains(md, "| -0.5" + s5 + " |"), md);
  BOOST_TEST(contains(md, "| eq22 | stance | continuous | 2 | 1 |"), md);
}

BOOST_AUTO_TEST_CASE(report_names_the_pi_part_that_dominates) {
  auto specs = referenceSpecs();
  // eq22 trial 0 fails its literal claim by a fall: Π while airborne dominates.
  specs[0].literal = -2;
  specs[0].deficit = 0.5;
  specs[0].Pi = 0.55;
  specs[0].Pi_flight = 0.45;
  const Json s = rep::summarise(parseAll(makeRows(specs, Run{})));
  const Json& w = group(s, "eq22")["literal"]["worst"];
  BOOST_TEST(w["explained_by"] == "Pi_flight");
  // (24), evaluated in the full floating base, subtracts W_rot: it is a candidate; U⁺ is not.
  BOOST_TEST(w["terms"].dump() == R"(["Pi_flight","Pi_partial","Pi_budget","Pi_rest","W_rot"])");
  const std::string md = rep::renderReport(s, {}, rep::PlotOutcome{}, {});
  BOOST_TEST(contains(md, "explained by \xCE\xA0 while the walker fell/was airborne = 0.45 J"), md);

  // Grounded, with Π split by cause (Pi_eps, Pi_hold): the hold dominates.
  specs[0].Pi_flight = 0;
  auto rows = makeRows(specs, Run{});
  rows[0]["explain"]["Pi_eps"] = 0.01;
  rows[0]["explain"]["Pi_hold"] = 0.54;
  const Json held = rep::summarise(parseAll(rows));
  BOOST_TEST(group(held, "eq22")["literal"]["worst"]["explained_by"] == "Pi_rest");
  const std::string md2 = rep::renderReport(held, {}, rep::PlotOutcome{}, {});
  BOOST_TEST(contains(md2,
                      "explained by \xCE\xA0 from \xCE\xB5 / sampling = 0.55 J (mostly sampling: "
                      "the zero-order hold)"),
             md2);
  BOOST_TEST(contains(md2, "by cause: \xCE\xB5 0.01 J, budget 0 J, hold 0.54 J"), md2);
}

BOOST_AUTO_TEST_CASE(plots_with_gnuplot_and_without) {
  TempDir tmp;
  writeRows(tmp / "run", makeRows(referenceSpecs(), Run{}));
  // No gnuplot: said in the report, never fatal; the scripts are still written.
  rep::ReportOptions missing;
  missing.gnuplot = "walker-no-such-gnuplot";
  rep::writeReport(rep::readTrials(tmp / "run"), tmp / "run", missing);
  BOOST_TEST(contains(readFile(tmp / "run" / "report.md"), "not found: plots skipped"));
  BOOST_TEST(fs::exists(tmp / "run" / "plots" / "eq22.gp"));
  BOOST_TEST(fs::exists(tmp / "run" / "plots" / "eq22.dat"));
  BOOST_TEST(!fs::exists(tmp / "run" / "plots" / "eq22.png"));

  // gnuplot (Debian's gnuplot-nox) is a required package (tools/bootstrap.sh): without it
  // this test fails rather than skip the half that draws.
  BOOST_TEST_REQUIRE(std::system("command -v gnuplot >/dev/null 2>&1") == 0,
                     "gnuplot not found: install gnuplot-nox (tools/bootstrap.sh)");
  rep::writeReport(rep::readTrials(tmp / "run"), tmp / "run", rep::ReportOptions{});
  const std::string md = readFile(tmp / "run" / "report.md");
  BOOST_TEST(contains(md, "![eq22](plots/eq22.png)"), md);
  BOOST_TEST(contains(md, "![eq27](plots/eq27.png)"), md);
  BOOST_TEST(!contains(md, "gnuplot failed"), md);
  for (const char* law : {"eq22", "eq27"}) {
    const fs::path png = tmp / "run" / "plots" / (std::string(law) + ".png");
    BOOST_REQUIRE(fs::exists(png));
    const std::string bytes = readFile(png);
    BOOST_TEST(bytes.substr(1, 3) == "PNG");
  }
}

BOOST_AUTO_TEST_CASE(report_tables_escape_cells_and_name_mixed_integrators) {
  auto rows = makeRows(referenceSpecs(), Run{});
  rows[2]["error"] = "stopped | non-finite\nstate";
  for (auto& r : rows)
    if (r["study"] == "rate") {
      r["integrator"] = "rk-merson";
      r["accuracy"] = 1e-6;
    }
  const Json s = rep::summarise(parseAll(rows));
  BOOST_TEST(s["integrator"] == "mixed");
  BOOST_TEST(s["integrators"].dump() == R"(["cpodes","rk-merson"])");
  const std::string md = rep::renderReport(s, {}, rep::PlotOutcome{}, {});
  BOOST_TEST(contains(md, "stopped \\| non-finite state"), md);
  BOOST_TEST(contains(md, "integrator cpodes, rk-merson, accuracy 1e-08, 1e-06"), md);
  BOOST_TEST(
      contains(md, "| eq22 | continuous, regularized, \xCE\xB5 = 0.01, cpodes 1e-08 | stance |"),
      md);
}
