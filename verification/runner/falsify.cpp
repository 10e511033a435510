#include <walker/verification/runner/falsify.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <memory>
#include <mutex>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <walker/controller/law_table.hpp>
#include <walker/core/constants.hpp>
#include <walker/core/json_reader.hpp>
#include <walker/io/files.hpp>
#include <walker/io/gnuplot.hpp>
#include <walker/io/process.hpp>
#include <walker/verification/runner/falsify_search.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/simulation/simulation.hpp>

namespace walker::verify {

namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

/// What is searched: the suite and robot, the job whose start is varied, its family.
struct Target {
  std::string suite_source, suite_text;
  Suite suite;
  model::Morphology morph;
  Job job;
  Family family;
  Finding claim = Finding::literal;
};

std::string suiteText(const std::string& name_or_path) {
  for (const std::string& n : suiteNames())
    if (n == name_or_path) return loadSuiteText(n);
  std::string text;
  if (auto problem = json::readFile(name_or_path, "a readable suite JSON file", text)) {
    json::ReadLog log;
    log.report(problem->path, problem->value, problem->expected);
    json::throwIfIssues(log, name_or_path, "suite file");
  }
  return text;
}

bool runsLaw(const std::vector<control::LawId>& laws, control::LawId law) {
  return std::find(laws.begin(), laws.end(), law) != laws.end();
}

std::string lawList(const std::vector<control::LawId>& laws) {
  std::string s;
  for (control::LawId id : laws) s += (s.empty() ? "" : ", ") + std::string(control::toString(id));
  return s;
}

/// The target in `suite` (loaded, its controller resolved for `morph`, or not yet).
Target targetOf(Suite suite, const model::Morphology* morph, const std::string& law_name,
                const std::string& claim, const std::string& family,
                const std::string& experiment) {
  Target t;
  t.suite = std::move(suite);
  control::LawId law;
  try {
    law = control::parseLawId(law_name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--law: ") + e.what());
  }
  if (claim != "literal" && claim != "gas")
    throw std::invalid_argument("--claim '" + claim + "': expected literal or gas");
  t.claim = claim == "gas" ? Finding::gas : Finding::literal;
  const control::Claim::Kind kind = control::lawInfo(law).claim.kind;
  if (kind == control::Claim::Kind::none)
    throw std::invalid_argument("--law " + law_name + ": the law has no claim to falsify");
  if (t.claim == Finding::gas && kind != control::Claim::Kind::lyapunov)
    throw std::invalid_argument("--claim gas: law " + law_name +
                                " claims passivity, not stability (GAS): use --claim literal");
  Job& j = t.job;
  j.law = law;
  j.trial = 0;
  std::string stream;
  std::string family_name = family;
  if (!experiment.empty()) {
    const auto& xs = t.suite.experiments;
    const auto it = std::find_if(xs.begin(), xs.end(),
                                 [&](const Experiment& x) { return x.name == experiment; });
    if (it == xs.end())
      throw std::invalid_argument("--experiment '" + experiment + "': suite " + t.suite.name +
                                  " has no experiment of that name");
    if (!runsLaw(it->laws, law))
      throw std::invalid_argument("--experiment " + experiment + ": it runs " + lawList(it->laws) +
                                  ", not --law " + law_name);
    if (!family.empty() && family != it->family)
      throw std::invalid_argument("--family " + family + ": experiment " + experiment +
                                  " runs on family " + it->family);
    family_name = it->family;
    j.study = Study::experiment;
    j.experiment = static_cast<int>(it - xs.begin());
    j.config = it->run;
    stream = "experiment/" + it->name + "/" + family_name;
  } else {
    if (family.empty()) throw std::invalid_argument("--family: required (or --experiment)");
    if (!runsLaw(t.suite.laws, law))
      throw std::invalid_argument("--law " + law_name + ": suite " + t.suite.name + " runs " +
                                  lawList(t.suite.laws));
    j.study = Study::main;
    j.config = t.suite.run;
    stream = "main/" + family_name;
  }
  const auto f = std::find_if(t.suite.families.begin(), t.suite.families.end(),
                              [&](const Family& x) { return x.name == family_name; });
  if (f == t.suite.families.end())
    throw std::invalid_argument("--family '" + family_name + "': suite " + t.suite.name +
                                " has no family of that name");
  t.family = *f;
  if (j.study == Study::main) {
    if (!t.family.laws.empty() && !runsLaw(t.family.laws, law))
      throw std::invalid_argument("--family " + family_name + ": it runs " +
                                  lawList(t.family.laws) + ", not --law " + law_name);
    if (t.family.duration > 0) j.config.spec.duration = t.family.duration;
  }
  j.family = family_name;
  j.seed = trialSeed(streamSeed(t.suite.master_seed, stream), 0);
  t.morph = morph ? *morph : model::loadMorphology(t.suite.morphology);
  if (!t.suite.controller) resolveController(t.suite, t.morph);
  return t;
}

Target makeTarget(const std::string& suite_name, const std::string& law_name,
                  const std::string& claim, const std::string& family,
                  const std::string& experiment) {
  Target t = targetOf(loadSuite(suite_name), nullptr, law_name, claim, family, experiment);
  t.suite_source = suite_name;
  t.suite_text = suiteText(suite_name);
  return t;
}

/// The family's box (falsify.hpp): joints, joint rates, roll, pitch, yaw, ω, v, lift.
SearchBox familyBox(const Family& f, const model::Morphology& m) {
  SearchBox b;
  auto add = [&](const std::string& name, double lo, double hi) {
    b.names.push_back(name);
    b.lo.push_back(lo);
    b.hi.push_back(hi);
  };
  const auto joints = m.joints();
  for (std::size_t k = 0; k < joints.size(); ++k)
    add("q:" + joints[k]->name, std::max(m.posture[k] - f.joint_range, joints[k]->lower),
        std::min(m.posture[k] + f.joint_range, joints[k]->upper));
  for (std::size_t k = 0; k < joints.size(); ++k)
    add("qdot:" + joints[k]->name, -f.joint_rate, f.joint_rate);
  const double tilt = f.tilt_deg * kPi / 180;
  add("roll", -tilt, tilt);
  add("pitch", -tilt, tilt);
  add("yaw", -kPi, kPi);
  for (const char* a : {"wx", "wy", "wz"}) add(a, -f.base_rate, f.base_rate);
  for (const char* a : {"vx", "vy", "vz"}) add(a, -f.base_speed, f.base_speed);
  add("lift", f.lift_min, f.lift_max);
  return b;
}

InitialState pointState(const std::vector<double>& x, std::size_t n) {
  InitialState s;
  s.q.assign(x.begin(), x.begin() + static_cast<long>(n));
  s.qdot.assign(x.begin() + static_cast<long>(n), x.begin() + static_cast<long>(2 * n));
  const double* r = x.data() + 2 * n;
  std::copy(r, r + 3, s.rpy);
  std::copy(r + 3, r + 6, s.w);
  std::copy(r + 6, r + 9, s.v);
  s.lift = r[9];
  return s;
}

InitialState recordState(const InitialRecord& r) {
  InitialState s;
  s.q = r.q;
  if (r.u.size() >= 6) {
    std::copy(r.u.begin(), r.u.begin() + 3, s.w);
    std::copy(r.u.begin() + 3, r.u.begin() + 6, s.v);
    s.qdot.assign(r.u.begin() + 6, r.u.end());
  }
  std::copy(r.base_rpy, r.base_rpy + 3, s.rpy);
  s.lift = r.lift;
  return s;
}

/// Every gating check but the claim's own passed, and the trial finished.
bool gatingExceptClaim(const TrialRow& r, std::string& note) {
  if (!r.ok) return note = "the trial did not finish: " + r.error, false;
  if (r.checks.empty()) return note = "no samples to check", false;
  for (CheckId id : r.checks.ids()) {
    if (id == CheckId::passivity_literal || id == CheckId::lyapunov_literal ||
        id == CheckId::gas || id == CheckId::expectation)
      continue;
    const CheckResult& c = *r.findCheck(id);
    if (c.gating && !c.pass) return note = checkInfo(id).name + ": " + c.detail, false;
  }
  return true;
}

const char* r_claim(Finding claim) { return claim == Finding::gas ? "gas" : "literal"; }

double claimRobustness(const TrialRow& r, Finding claim) {
  return claim == Finding::gas ? r.robustness.gas : r.robustness.literal;
}

Json specJson(const Target& t, const FalsifyOptions& o) {
  return Json{{"suite", t.suite_source},
              {"suite_text", t.suite_text},
              {"morphology_digest", checksum(model::toJson(t.morph))},
              {"law", o.law},
              {"claim", o.claim},
              {"family", t.job.family},
              {"experiment", o.experiment},
              {"seed", std::to_string(o.seed)},
              {"budget", o.budget}};
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string curveScript() {
  return "set terminal pngcairo size 900,540\nset output 'curve.png'\n"
         "set title 'walker falsify: least robustness found against simulations'\n"
         "set xlabel 'simulations'\nset ylabel 'sign(r) log10(1 + |r|), r the least robustness'\n"
         "set grid\nset key top right\nset yzeroaxis\n"
         "f(r) = r >= 0 ? log10(1 + r) : -log10(1 - r)\n"
         "plot 'curve.dat' using 1:(f($2)) with steps lw 2 title 'CRS2 + BOBYQA', \\\n"
         "     '' using 1:(f($3)) with steps lw 2 dt 2 title 'random sampling', \\\n"
         "     0 with lines lc 'black' notitle\n";
}

Json resultJson(const SearchResult& r, const std::string& method) {
  Json j{{"method", method},
         {"evaluations", r.evaluations.size()},
         {"worst_robustness", std::isfinite(r.worst()) ? Json(r.worst()) : Json(nullptr)},
         {"worst_evaluation", r.best},
         {"first_violation", r.first_violation},
         {"gating_failures", r.gating_failures}};
  return j;
}

void writeWorst(const fs::path& file, const Json& spec, const SearchResult& r, const SearchBox& box,
                const std::string& method) {
  if (r.best < 0) return;
  const Trace& t = r.evaluations[static_cast<std::size_t>(r.best)];
  Json point = Json::object();
  for (std::size_t i = 0; i < box.names.size(); ++i) point[box.names[i]] = t.x[i];
  Json rec = Json::parse(t.e.record);
  Json j{{"falsify", spec},       {"method", method}, {"evaluation", r.best},
         {"phase", t.phase},      {"point", point},   {"robustness", t.e.robustness},
         {"state", rec["state"]}, {"row", rec["row"]}};
  io::writeFileAtomically(file, j.dump(1) + "\n");
}

}  // namespace

int runFalsify(const FalsifyOptions& opt, std::ostream& out) {
  if (opt.budget < 1)
    throw std::invalid_argument("--budget " + std::to_string(opt.budget) +
                                ": expected at least 1 simulation");
  if (opt.threads < 1)
    throw std::invalid_argument("--threads " + std::to_string(opt.threads) + ": expected >= 1");
  const Target t = makeTarget(opt.suite, opt.law, opt.claim, opt.family, opt.experiment);
  const fs::path dir = opt.out_dir;
  io::ensureWritableDirectory(dir);
  const io::DirectoryLock lock(dir, "walker falsify");
  const SearchBox box = familyBox(t.family, t.morph);
  const std::size_t n = static_cast<std::size_t>(t.morph.jointCount());
  std::mutex progress;
  auto objective = [&](const char* method, std::atomic<int>& count) {
    return [&, method](const std::vector<double>& x) {
      JobRun run;
      run.initial = pointState(x, n);
      std::vector<double> q, u;
      run.on_start = [&](const std::vector<double>& q0, const std::vector<double>& u0) {
        q = q0, u = u0;
      };
      const TrialRow row = runJob(t.suite, t.morph, t.job, run);
      Evaluation e;
      e.gating_passed = gatingExceptClaim(row, e.note);
      e.robustness = claimRobustness(row, t.claim);
      e.record =
          Json{{"state", {{"q", q}, {"u", u}}}, {"row", Json::parse(toJsonLine(row))}}.dump();
      const int k = ++count;
      if (k % 20 == 0 || k == opt.budget) {
        std::lock_guard<std::mutex> g(progress);
        std::fprintf(stderr, "falsify: %s %d/%d\n", method, k, opt.budget);
      }
      return e;
    };
  };
  std::atomic<int> n_search{0}, n_random{0};
  const auto start = std::chrono::steady_clock::now();
  SearchResult random;
  std::future<SearchResult> beside;
  const int random_threads = std::max(1, opt.threads - 1);
  if (opt.random && opt.threads > 1)
    beside = std::async(std::launch::async, [&] {
      return randomSampling(box, objective("random", n_random), opt.budget, opt.seed,
                            random_threads);
    });
  SearchOptions so;
  so.budget = opt.budget;
  so.seed = opt.seed;
  const SearchResult found = search(box, objective("search", n_search), so);
  if (beside.valid())
    random = beside.get();
  else if (opt.random)
    random = randomSampling(box, objective("random", n_random), opt.budget, opt.seed, 1);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const Json spec = specJson(t, opt);
  writeWorst(dir / "worst.json", spec, found, box, "search");
  if (opt.random) writeWorst(dir / "random-worst.json", spec, random, box, "random");
  std::ostringstream csv, dat, evals;
  csv << "evaluation,search_robustness,search_gating_passed,search_best,random_robustness,"
         "random_gating_passed,random_best\n";
  const std::size_t rows = std::max(found.evaluations.size(), random.evaluations.size());
  auto cell = [](const SearchResult& r, std::size_t i, bool best) {
    if (i >= r.evaluations.size()) return std::string(best ? "," : ",");
    const Trace& t = r.evaluations[i];
    return (std::isnan(t.e.robustness) ? std::string() : fmt(t.e.robustness)) + "," +
           (t.e.gating_passed ? "1" : "0");
  };
  for (std::size_t i = 0; i < rows; ++i) {
    auto best = [&](const SearchResult& r) {
      return i < r.best_so_far.size() && !std::isnan(r.best_so_far[i]) ? fmt(r.best_so_far[i])
                                                                       : std::string();
    };
    csv << i + 1 << "," << cell(found, i, false) << "," << best(found) << ","
        << cell(random, i, false) << "," << best(random) << "\n";
    const std::string bs = best(found), br = best(random);
    dat << i + 1 << " " << (bs.empty() ? "NaN" : bs) << " " << (br.empty() ? "NaN" : br) << "\n";
  }
  for (const SearchResult* r : std::vector<const SearchResult*>{&found, &random})
    for (std::size_t i = 0; i < r->evaluations.size(); ++i) {
      const Trace& tr = r->evaluations[i];
      Json e = Json::object();
      e["method"] = r == &found ? "search" : "random";
      e["evaluation"] = i;
      e["phase"] = tr.phase;
      e["x"] = tr.x;
      e["robustness"] = std::isfinite(tr.e.robustness) ? Json(tr.e.robustness) : Json(nullptr);
      e["gating_passed"] = tr.e.gating_passed;
      e["note"] = tr.e.note;
      evals << e.dump() << "\n";
    }
  io::writeFileAtomically(dir / "curve.csv", csv.str());
  io::writeFileAtomically(dir / "curve.dat", dat.str());
  io::writeFileAtomically(dir / "curve.gp", curveScript());
  io::writeFileAtomically(dir / "evaluations.jsonl", evals.str());
  std::string plot_problem;
  if (io::findProgram(opt.gnuplot).empty())
    plot_problem = "gnuplot (`" + opt.gnuplot + "`) not found: curve.png not drawn";
  else
    plot_problem = io::runGnuplot(opt.gnuplot, dir, "curve", dir);
  Json summary{{"falsify", spec},
               {"box", box.names.size()},
               {"wall_seconds", wall},
               {"search", resultJson(found, "CRS2-LM then BOBYQA")}};
  if (opt.random) summary["random"] = resultJson(random, "uniform random sampling");
  Json s = summary;
  s["falsify"].erase("suite_text");
  io::writeFileAtomically(dir / "summary.json", s.dump(1) + "\n");

  out << "falsify " << opt.law << " (" << opt.claim << ") on "
      << (opt.experiment.empty()
              ? "family " + t.job.family
              : "experiment " + opt.experiment + " (family " + t.job.family + ")")
      << " of suite " << t.suite.name << ": " << opt.budget << " simulations per method, seed "
      << opt.seed << ", " << fmt(wall) << " s\n";
  auto line = [&](const char* name, const SearchResult& r) {
    out << "  " << name << ": worst robustness "
        << (r.best >= 0 ? fmt(r.worst()) + " at simulation " + std::to_string(r.best + 1)
                        : std::string("none (no simulation passed gating)"))
        << "; first violation "
        << (r.first_violation >= 0 ? "at simulation " + std::to_string(r.first_violation + 1)
                                   : std::string("none"))
        << "; gating failures " << r.gating_failures << "\n";
  };
  line("search (CRS2 + BOBYQA)", found);
  if (opt.random) line("random sampling      ", random);
  out << "Wrote " << (dir / "worst.json").string() << " (replay: walker simulate --initial "
      << (dir / "worst.json").string() << "), curve.csv, curve.png, evaluations.jsonl, "
      << "summary.json\n";
  if (!plot_problem.empty()) out << "note: " << plot_problem << "\n";
  return found.best >= 0 ? 0 : 1;
}

TrialRow falsifyJobRow(const Suite& suite, const model::Morphology& morph, const Job& job,
                       TrialRow planned) {
  const FalsifySearch& f = suite.falsify.at(static_cast<std::size_t>(job.falsify));
  const Target t = targetOf(suite, &morph, control::toString(f.law), enumToString(f.claim),
                            f.experiment.empty() ? f.family : "", f.experiment);
  const SearchBox box = familyBox(t.family, t.morph);
  const std::size_t n = static_cast<std::size_t>(t.morph.jointCount());
  // Both methods on this thread, one trial after the other: the runner runs jobs in
  // parallel.  Their rows in evaluation order.
  std::vector<TrialRow> rows;
  std::vector<std::pair<std::vector<double>, std::vector<double>>> starts;
  const Objective objective = [&](const std::vector<double>& x) {
    JobRun run;
    run.initial = pointState(x, n);
    std::pair<std::vector<double>, std::vector<double>> start;
    run.on_start = [&](const std::vector<double>& q, const std::vector<double>& u) {
      start = {q, u};
    };
    rows.push_back(runJob(t.suite, t.morph, t.job, run));
    starts.push_back(start);
    Evaluation e;
    e.gating_passed = gatingExceptClaim(rows.back(), e.note);
    e.robustness = claimRobustness(rows.back(), t.claim);
    return e;
  };
  SearchOptions so;
  so.budget = f.budget;
  so.seed = job.seed;
  const SearchResult found = search(box, objective, so);
  const std::size_t searched = rows.size();
  const SearchResult random = randomSampling(box, objective, f.budget, job.seed, 1);
  const std::size_t pick = found.best >= 0 ? static_cast<std::size_t>(found.best) : 0;
  const TrialRow& w = rows.at(pick);
  TrialRow row = std::move(planned);
  row.ok = w.ok;
  row.error = w.error;
  row.t_end = w.t_end;
  row.steps = w.steps;
  row.wall_seconds = 0;
  for (const TrialRow& r : rows) row.wall_seconds += r.wall_seconds;
  row.integrator_messages = w.integrator_messages;
  row.initial = w.initial;
  row.start_residual = w.start_residual;
  row.start_feet_loaded = w.start_feet_loaded;
  row.checks = w.checks;
  row.gas = w.gas;
  row.linear = w.linear;
  row.literal_deficit = w.literal_deficit;
  row.literal_deficit_settled = w.literal_deficit_settled;
  row.blew_up = w.blew_up;
  row.peak_energy = w.peak_energy;
  row.robot_energy = w.robot_energy;
  row.explain = w.explain;
  row.final = w.final;
  row.ledger = w.ledger;
  row.peak_tau_pss = w.peak_tau_pss;
  row.robustness = w.robustness;
  FalsifyRecord& x = row.falsify;
  x.ran = true;
  x.budget = f.budget;
  x.search_worst = found.worst();
  x.random_worst = random.worst();
  x.search_worst_at = found.best;
  x.random_worst_at = random.best;
  x.search_first_violation = found.first_violation;
  x.random_first_violation = random.first_violation;
  x.search_gating_failures = found.gating_failures;
  x.random_gating_failures = random.gating_failures;
  x.q = starts.at(pick).first;
  x.u = starts.at(pick).second;
  (void)searched;
  // A finding: it fails the suite only when no trial of the search passed gating (then
  // the row is its first trial's, whose gating failure names the problem).
  row.gating_passed = found.best >= 0;
  if (found.best < 0 && row.ok) {
    row.ok = false;
    row.error = "falsify: no trial of the search passed gating (first: " +
                found.evaluations.front().e.note + ")";
  }
  return row;
}

Replay replayFalsified(const std::string& row_file, const std::string& csv_file) {
  std::string text;
  if (auto problem = json::readFile(row_file, "a row file written by walker falsify", text)) {
    json::ReadLog log;
    log.report(problem->path, problem->value, problem->expected);
    json::throwIfIssues(log, row_file, "row file");
  }
  Json j;
  try {
    j = Json::parse(text);
  } catch (const std::exception& e) {
    throw std::invalid_argument(row_file + ": not JSON: " + e.what());
  }
  auto need = [&](const Json& o, const char* key, const std::string& path) -> const Json& {
    if (!o.is_object() || !o.contains(key))
      throw std::invalid_argument(row_file + ": missing key \"" + path + key +
                                  "\" (not a row file of walker falsify)");
    return o.at(key);
  };
  try {
    const Json& spec = need(j, "falsify", "");
    const std::string suite = need(spec, "suite", "falsify.").get<std::string>();
    Target t = makeTarget(suite, need(spec, "law", "falsify.").get<std::string>(),
                          need(spec, "claim", "falsify.").get<std::string>(),
                          need(spec, "family", "falsify.").get<std::string>(),
                          need(spec, "experiment", "falsify.").get<std::string>());
    if (t.suite_text != need(spec, "suite_text", "falsify.").get<std::string>())
      throw std::invalid_argument(row_file + ": suite " + suite +
                                  " is not the suite the row was found with (its text changed)");
    if (checksum(model::toJson(t.morph)) !=
        need(spec, "morphology_digest", "falsify.").get<std::string>())
      throw std::invalid_argument(row_file + ": the robot " + t.suite.morphology +
                                  " changed since the row was found (morphology digest)");
    const Json& state = need(j, "state", "");
    const Json& row_json = need(j, "row", "");
    const Json& initial = need(row_json, "initial", "row.");
    InitialRecord rec;
    rec.q = need(initial, "q", "row.initial.").get<std::vector<double>>();
    rec.u = need(initial, "u", "row.initial.").get<std::vector<double>>();
    const auto rpy = need(initial, "base_rpy", "row.initial.").get<std::vector<double>>();
    if (rpy.size() != 3)
      throw std::invalid_argument(row_file + ": row.initial.base_rpy: expected 3 angles");
    std::copy(rpy.begin(), rpy.end(), rec.base_rpy);
    rec.lift = need(initial, "lift", "row.initial.").get<double>();
    const Json& stored =
        need(need(row_json, "robustness", "row."), r_claim(t.claim), "row.robustness.");
    if (!stored.is_number())
      throw std::invalid_argument(row_file + ": row.robustness." + r_claim(t.claim) +
                                  ": the row has no robustness of its claim to reproduce");
    JobRun run;
    run.exact_start = std::make_pair(need(state, "q", "state.").get<std::vector<double>>(),
                                     need(state, "u", "state.").get<std::vector<double>>());
    run.initial = recordState(rec);
    std::ostringstream csv;
    std::unique_ptr<model::WalkerModel> layout;  // the CSV's column names
    std::unique_ptr<sim::CsvWriter> writer;
    if (!csv_file.empty()) {
      io::refuseOverwritingInputs(csv_file, {row_file}, "simulate --initial");
      layout = std::make_unique<model::WalkerModel>(t.morph);
      layout->finalize();
      writer = std::make_unique<sim::CsvWriter>(csv, *layout, t.job.law);
      run.on_sample = [&](const sim::Sample& x) { writer->write(x); };
    }
    Replay r;
    r.claim = r_claim(t.claim);
    r.row = runJob(t.suite, t.morph, t.job, run);
    if (writer) io::writeFileAtomically(csv_file, csv.str());
    r.recorded = stored.get<double>();
    r.replayed = claimRobustness(r.row, t.claim);
    const Json again = Json::parse(toJsonLine(r.row));
    r.reproduced = again.at("robustness").at(r.claim) == stored;
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(row_file + ": a key of the wrong type: " + e.what());
  }
}

}  // namespace walker::verify
