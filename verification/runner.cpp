#include "verification/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "verification/checks.hpp"
#include "verification/report.hpp"
#include "verification/simulation.hpp"

namespace walker::verify {
namespace {

using nlohmann::json;

// The suite runs on any robot with at least two feet (the stance families put it down on
// them); a walker morphology always has them.
void requireSuiteRobot(const model::Morphology& m) {
  if (m.footCount() < 2)
    throw std::invalid_argument("morphology " + m.name + " has " + std::to_string(m.footCount()) +
                                " foot: the suite needs a robot with at least two feet");
}

const Family& findFamily(const Suite& s, const std::string& name) {
  for (const Family& f : s.families)
    if (f.name == name) return f;
  throw std::invalid_argument("suite " + s.name + ": no family named '" + name +
                              "' (the convergence studies start from 'stance')");
}

host::HostOptions hostOptions(const Suite& suite, const model::Morphology& m, const Job& job,
                              SplitMix64& rng) {
  const int n = m.jointCount();
  host::HostOptions ho;
  ho.law.id = job.law;
  ho.law.gains = control::Gains::defaults(n);
  ho.law.pss.form = job.config.pss;
  ho.law.pss.eps = job.config.eps;
  ho.law.pss.budget = job.law == control::LawId::eq36 ? job.config.law36_budget
                                                       : job.config.pss_budget;
  ho.mode = job.config.mode;
  ho.rate_hz = job.config.rate_hz;
  if (job.config.tier == "realistic") {
    ho.sensing = true;
    ho.sensors.gaf = job.config.gaf;
    ho.torque_limits = true;
    ho.torque_scale = job.config.torque_scale;
  }
  if (control::lawInfo(job.law).tracking) {
    // q_d = posture + a sin(2π f t + φ), f and φ drawn per joint from the trial's stream.
    Eigen::VectorXd q0(n), a(n), f(n), phi(n);
    for (int k = 0; k < n; ++k) {
      q0[k] = m.posture[k];
      a[k] = suite.track_amplitude;
      f[k] = rng.uniform(suite.track_freq_min, suite.track_freq_max);
      phi[k] = rng.uniform(0, 2 * M_PI);
    }
    ho.reference = std::make_shared<control::Sinusoids>(q0, a, f, phi);
  }
  return ho;
}

void applyInitialState(sim::Simulation& sim, const InitialState& x) {
  model::WalkerModel& m = sim.model();
  SimTK::State& s = sim.initialState();
  m.setPose(s, x.q, x.rpy[0], x.rpy[1], x.rpy[2], x.lift, 0.0);
  for (int i = 0; i < 3; ++i) {
    s.updU()[m.baseU() + i] = x.w[i];
    s.updU()[m.baseU() + 3 + i] = x.v[i];
  }
  for (int k = 0; k < m.jointCount(); ++k) s.updU()[m.joints()[k].u] = x.qdot[k];
}

json checkJson(const CheckResult& c) {
  return {{"pass", c.pass}, {"margin", c.margin}, {"worst", c.worst}, {"tol", c.tol},
          {"t_worst", c.t_worst}, {"gating", c.gating}};
}

json ledgerJson(const host::Ledger& l) {
  return {{"W_act", l.W_act}, {"W_c", l.W_c}, {"W_rel", l.W_rel}, {"W_rot", l.W_rot},
          {"D_j", l.D_j}, {"Pi", l.Pi}, {"Pi_eps", l.Pi_eps}, {"Pi_budget", l.Pi_budget},
          {"Pi_hold", l.Pi_hold}, {"Pi_flight", l.Pi_flight}, {"A_f", l.A_f},
          {"A_j", l.A_j}, {"A_c", l.A_c}, {"U", l.U}, {"U_plus", l.U_plus}};
}

// JSON has no infinity or NaN: a check that did not constrain anything has margin +inf,
// written as a large finite number; NaN as null.
json finite(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? 1e300 : -1e300;
  return x;
}

void sanitize(json& j) {
  if (j.is_object() || j.is_array()) {
    for (auto& v : j) sanitize(v);
  } else if (j.is_number_float()) {
    j = finite(j.get<double>());
  }
}

// The summary table on the terminal: one line per law, configuration and family.
void printSummary(const report::Json& summary, std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line, "%-5s %-26s %-7s %6s %6s %8s %8s %9s %9s %7s\n", "law",
                "configuration", "family", "trials", "errors", "physics", "closure", "accounted",
                "literal", "GAS");
  out << line;
  for (const auto& g : summary.value("groups", report::Json::array())) {
    auto frac = [&](const char* check) -> std::string {
      const auto& c = g.value("checks", report::Json::object());
      if (!c.contains(check)) return "-";
      return std::to_string(c[check].value("passed", 0)) + "/" + std::to_string(c[check].value("run", 0));
    };
    auto either = [&](const char* a, const char* b) { return frac(a) != "-" ? frac(a) : frac(b); };
    // A short label: mode and rate, PSS form; realistic: GAF source and torque scale.
    std::string config = g.value("mode", "") == "sampled"
                             ? std::to_string(static_cast<int>(g.value("rate_hz", 0.0))) + " Hz"
                             : "continuous";
    config += " " + g.value("pss", "").substr(0, 3);
    if (g.value("tier", "ideal") == "realistic") {
      char t[64];
      std::snprintf(t, sizeof t, " %s x%g", g.value("gaf", "").c_str(), g.value("torque_scale", 1.0));
      config += t;
    }
    std::snprintf(line, sizeof line, "%-5s %-26s %-7s %6d %6zu %8s %8s %9s %9s %7s\n",
                  g.value("law", "").c_str(), config.c_str(),
                  g.value("family", "").c_str(), g.value("trials", 0),
                  g.value("errors", report::Json::array()).size(), frac("physics").c_str(),
                  frac("closure").c_str(),
                  either("passivity_accounted", "lyapunov_accounted").c_str(),
                  either("passivity_literal", "lyapunov_literal").c_str(), frac("gas").c_str());
    out << line;
  }
  out << (summary.value("gating_passed", false) ? "All gating checks passed.\n"
                                                : "GATING FAILURES: see report.md.\n");
}

}  // namespace

InitialState drawInitialState(const Family& f, const model::Morphology& m, SplitMix64& rng) {
  InitialState x;
  const auto joints = m.joints();
  const double tilt = f.tilt_deg * M_PI / 180;
  for (std::size_t k = 0; k < joints.size(); ++k)
    x.q.push_back(std::clamp(m.posture[k] + rng.uniform(-f.joint_range, f.joint_range),
                             joints[k]->lower, joints[k]->upper));
  for (std::size_t k = 0; k < joints.size(); ++k)
    x.qdot.push_back(rng.uniform(-f.joint_rate, f.joint_rate));
  x.rpy[0] = rng.uniform(-tilt, tilt);
  x.rpy[1] = rng.uniform(-tilt, tilt);
  x.rpy[2] = rng.uniform(-M_PI, M_PI);
  for (double& w : x.w) w = rng.uniform(-f.base_rate, f.base_rate);
  for (double& v : x.v) v = rng.uniform(-f.base_speed, f.base_speed);
  x.lift = rng.uniform(f.lift_min, f.lift_max);
  return x;
}

json runJob(const Suite& suite, const model::Morphology& morph, const Job& job) {
  const control::LawInfo& info = control::lawInfo(job.law);
  SplitMix64 rng(job.seed);
  const InitialState x0 = drawInitialState(findFamily(suite, job.family), morph, rng);
  json row = {{"job", job.index},
              {"study", job.study},
              {"law", control::toString(job.law)},
              {"mode", host::toString(job.config.mode)},
              {"pss", control::toString(job.config.pss)},
              {"eps", job.config.eps},
              {"rate_hz", job.config.mode == host::Mode::sampled ? json(job.config.rate_hz) : json()},
              {"integrator", sim::toString(job.config.integrator)},
              {"accuracy", job.config.accuracy},
              {"tier", job.config.tier},
              {"gaf", job.config.tier == "realistic" ? control::toString(job.config.gaf) : "exact"},
              {"torque_scale", job.config.torque_scale},
              {"family", job.family},
              {"trial", job.trial},
              {"seed", job.seed}};
  std::vector<double> u0 = {x0.w[0], x0.w[1], x0.w[2], x0.v[0], x0.v[1], x0.v[2]};
  u0.insert(u0.end(), x0.qdot.begin(), x0.qdot.end());
  row["initial"] = {{"q", x0.q}, {"u", u0}, {"base_rpy", {x0.rpy[0], x0.rpy[1], x0.rpy[2]}},
                    {"lift", x0.lift}};
  std::vector<sim::Sample> samples;
  sim::RunResult r;
  try {
    sim::SimOptions so;
    so.duration = job.config.duration;
    so.output_interval = job.config.output_interval;
    so.integrator = job.config.integrator;
    so.accuracy = job.config.accuracy;
    so.max_steps = suite.max_steps;
    so.max_wall_seconds = suite.max_wall_seconds;
    sim::Simulation simulation(morph, hostOptions(suite, morph, job, rng), so);
    applyInitialState(simulation, x0);
    r = simulation.run([&](const sim::Sample& s) { samples.push_back(s); });
  } catch (const std::exception& e) {
    r.stop_reason = std::string("set-up failed: ") + e.what();
  }
  row["t_end"] = r.t_end;
  row["steps"] = r.steps;
  row["wall_seconds"] = r.wall_seconds;
  if (!r.finished) {
    row["status"] = "error";
    row["error"] = r.stop_reason;
  } else {
    row["status"] = "ok";
  }
  if (samples.size() >= 2) {
    CheckOptions co;
    co.accuracy = job.config.accuracy;
    co.e_tol = suite.e_tol;
    co.u_tol = suite.u_tol;
    TrialChecks c = runChecks(info, samples, co, suite.expect_literal.count(job.law) > 0,
                              suite.expect_gas.count(job.law) > 0);
    if (job.config.tier == "realistic") {
      // SPEC.md section 5, tiers: the realistic robot's claims are margins and violation
      // counts, not gates.  Physics and closure still gate: they test the set-up and the
      // ledger, which must hold whatever the sensors do.
      for (CheckResult* k : {&c.passivity_literal, &c.passivity_accounted, &c.lyapunov_literal,
                             &c.lyapunov_accounted})
        k->gating = false;
      c.gas.gating = false;
    }
    json checks = {{"physics", checkJson(c.physics)}};
    if (c.closure.ran) checks["closure"] = checkJson(c.closure);
    if (c.passivity_literal.ran) checks["passivity_literal"] = checkJson(c.passivity_literal);
    if (c.passivity_accounted.ran) checks["passivity_accounted"] = checkJson(c.passivity_accounted);
    if (c.lyapunov_literal.ran) checks["lyapunov_literal"] = checkJson(c.lyapunov_literal);
    if (c.lyapunov_accounted.ran) checks["lyapunov_accounted"] = checkJson(c.lyapunov_accounted);
    if (c.gas.ran)
      checks["gas"] = {{"pass", c.gas.converged}, {"converged", c.gas.converged},
                       {"time", finite(c.gas.time)}, {"margin", c.gas.converged ? 1.0 : -1.0},
                       {"gating", c.gas.gating}};
    row["checks"] = checks;
    row["literal_deficit"] = c.literal_deficit;
    const sim::Sample& first = samples.front();
    const sim::Sample& last = samples.back();
    bool flight = false, fell = false, touched = false;
    double peak = 0;
    const double z0 = first.trunk_pos[2];
    for (const auto& s : samples) {
      // Airborne: no foot on the ground after the walker had touched it (a stance start
      // "just touching" has no contact force at t = 0).
      flight = flight || (touched && s.feet_in_contact == 0);
      touched = touched || s.feet_in_contact > 0;
      fell = fell || s.trunk_pos[2] < 0.6 * z0 || std::abs(s.trunk_rpy[0]) > 20 * M_PI / 180 ||
             std::abs(s.trunk_rpy[1]) > 20 * M_PI / 180;
      peak = std::max(peak, s.max_abs_tau_pss);
    }
    const host::Ledger& L = last.ledger;
    row["explain"] = {{"Pi", L.Pi}, {"Pi_flight", L.Pi_flight}, {"Pi_budget", L.Pi_budget},
                      {"Pi_eps", L.Pi_eps}, {"Pi_hold", L.Pi_hold}, {"W_rot", L.W_rot},
                      {"U_plus", L.U_plus}, {"flight", flight}, {"fell", fell}};
    row["final"] = {{"e_inf", last.e_inf}, {"u_norm", last.u_norm}, {"V0", first.storage()},
                    {"VT", last.storage()},
                    {"V_ratio", first.storage() > 0 ? last.storage() / first.storage() : 0.0},
                    {"convergence_time", finite(c.gas.time)},
                    {"trunk_height", last.trunk_pos[2]}};
    row["ledger"] = ledgerJson(L);
    row["peak_tau_pss"] = peak;
    row["gating_passed"] = r.finished && c.gatingPassed();
  } else {
    row["gating_passed"] = false;
  }
  sanitize(row);
  return row;
}

Suite effectiveSuite(const VerifyOptions& opt) {
  Suite s = loadSuite(opt.suite);
  if (!opt.laws.empty()) {
    s.laws = opt.laws;
    std::vector<control::LawId> conv;
    for (auto id : s.convergence.laws)
      if (std::find(opt.laws.begin(), opt.laws.end(), id) != opt.laws.end()) conv.push_back(id);
    s.convergence.laws = conv;
  }
  if (opt.trials >= 0)
    for (Family& f : s.families) f.trials = opt.trials;
  if (opt.seed) s.master_seed = *opt.seed;
  if (!opt.morphology.empty()) s.morphology = opt.morphology;
  if (!opt.convergence) s.convergence.laws.clear();
  return s;
}

int runVerify(const VerifyOptions& opt, std::ostream& out) {
  if (opt.shards < 1 || opt.shard < 0 || opt.shard >= opt.shards)
    throw std::invalid_argument("shard " + std::to_string(opt.shard) + "/" +
                                std::to_string(opt.shards) + ": expected i/K with 0 <= i < K");
  const Suite suite = effectiveSuite(opt);
  const model::Morphology morph = model::loadMorphology(suite.morphology);
  requireSuiteRobot(morph);
  const std::vector<Job> all = planJobs(suite);
  std::vector<Job> jobs;
  for (const Job& j : all)
    if (j.index % opt.shards == opt.shard) jobs.push_back(j);
  for (const Job& j : jobs) findFamily(suite, j.family);  // bad suites fail before running

  const int threads = std::max(1, opt.threads > 0 ? opt.threads
                                                  : static_cast<int>(std::thread::hardware_concurrency()));
  std::filesystem::create_directories(opt.out_dir);
  // Rows are appended to a partial file as they finish, so that nothing is lost if the
  // run is interrupted; trials.jsonl is written in job order at the end.
  std::ofstream partial(opt.out_dir + "/trials.partial.jsonl");
  std::vector<json> rows(jobs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex io;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string version = WALKER_VERSION;
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      json row = runJob(suite, morph, jobs[i]);
      row["jobs_total"] = all.size();
      row["suite"] = suite.name;
      row["master_seed"] = suite.master_seed;
      row["version"] = version;
      std::lock_guard<std::mutex> lock(io);
      partial << row.dump() << "\n" << std::flush;
      rows[i] = std::move(row);
      const std::size_t k = ++done;
      if (opt.progress) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "\r[%zu/%zu] %5.0f s  %-5s %-6s %-7s trial %-3d    ", k, jobs.size(),
                     el, control::toString(jobs[i].law), jobs[i].study.c_str(),
                     jobs[i].family.c_str(), jobs[i].trial);
        std::fflush(stderr);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (opt.progress) std::fprintf(stderr, "\n");
  partial.close();

  std::ofstream f(opt.out_dir + "/trials.jsonl");
  for (const json& r : rows) f << r.dump() << "\n";
  f.close();
  std::filesystem::remove(opt.out_dir + "/trials.partial.jsonl");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report::ReportOptions ro;
  char line[200];
  std::snprintf(line, sizeof line, "Ran %zu trials in %.1f s on %d thread(s) (%.2f trials/s)%s.",
                jobs.size(), wall, threads, jobs.size() / std::max(wall, 1e-9),
                opt.shards > 1 ? (", shard " + std::to_string(opt.shard) + "/" +
                                  std::to_string(opt.shards)).c_str()
                               : "");
  ro.notes.push_back(line);
  const report::Json summary = report::writeReport(report::readTrials(opt.out_dir), opt.out_dir, ro);
  printSummary(summary, out);
  out << line << "\n" << "Wrote " << opt.out_dir << "/trials.jsonl, summary.json, report.md\n";
  return summary.value("gating_passed", false) ? 0 : 1;
}

}  // namespace walker::verify
