// walker-bench's throughput cases: simulated seconds per wall second of the laws' runs
// (ideal and realistic, each integrator), the cost of writing the trajectory, issue 22's
// guards, the realistic crawl and the verification suite's trials per second, each speed
// with the residuals of the same run (benchmarks/README.md).
#include <walker/benchmarks/walker_bench.hpp>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <walker/benchmarks/bench_support.hpp>
#include <walker/controller/gait.hpp>
#include <walker/io/files.hpp>
#include <walker/model/gait_geometry.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/simulation/run_spec.hpp>
#include <walker/verification/runner/runner.hpp>

namespace walker::bench {
namespace {

constexpr double kSimWallCap = 30.0;      // [s] wall budget of one throughput run
constexpr double kStalledWallCap = 10.0;  // [s] the same for a case known to crawl

// ---------------------------------------------------------------------------------------
// Simulation throughput: simulated seconds per wall second, with the closure and the
// physics balance residuals beside it.

// The tiers are the verification's (verification/simulation/run_kinds.hpp): ideal, continuous;
// realistic, sampled with actuator limits.  The cases keep exact sensors (throughputSetup).
using verify::Tier;

/// The physics-balance and closure residuals of one run, from its samples: printed beside
/// every speed figure, so that a speed-up bought with accuracy shows.
struct Residuals {
  explicit Residuals(control::LawId law) : id(law) {}
  void add(const sim::Sample& s) {
    if (!have_first) first = s, have_first = true;
    physics = std::max(physics, std::abs(s.physicsEnergy() - first.physicsEnergy()));
    scale = std::max(scale, std::abs(s.physicsEnergy()));
    const double c = bench::closureResidual(id, first, s);
    if (std::isfinite(c)) closure = std::max(closure, std::abs(c));
    Pi = s.ledger.Pi - first.ledger.Pi;
    W_rot = s.ledger.W_rot - first.ledger.W_rot;
    if (s.has_step_error) {  // rk-merson-fixed: the run's own estimate, as the checks sum it
      doubling = true;
      const sim::Sample delta = sim::stepErrorSample(s);
      est_physics += std::abs(delta.physicsEnergy());
      const double c = bench::closureResidual(id, sim::Sample{}, delta);
      if (std::isfinite(c)) est_closure += std::abs(c);
    }
  }
  /// Counters physics_J, tol_J (10·accuracy·max(1, |E|); for rk-merson-fixed its
  /// step-doubling estimate, as the checks take it), and for a law with a claim closure_J,
  /// closure_over_tol, Pi_J (and W_rot_J).
  void report(benchmark::State& st, double accuracy) const {
    const double rounding = 1e-9 * scale;
    const double tol = doubling ? est_physics + rounding : 10 * accuracy * scale;
    const double closure_tol = doubling ? est_closure + rounding : tol;
    st.counters["physics_J"] = physics;
    st.counters["tol_J"] = tol;
    if (control::lawInfo(id).claim.kind != control::Claim::Kind::none) {
      st.counters["closure_J"] = closure;
      st.counters["closure_over_tol"] = closure / closure_tol;
      st.counters["Pi_J"] = Pi;
      if (control::lawInfo(id).claim.W_rot) st.counters["W_rot_J"] = W_rot;
    }
  }
  control::LawId id;
  sim::Sample first;
  bool have_first = false;
  double physics = 0, closure = 0, scale = 1, Pi = 0, W_rot = 0;
  bool doubling = false;
  double est_physics = 0, est_closure = 0;
};

/// The run of a throughput case (see the README's cases): the law with the benchmarks'
/// parameters (default gains, regularized PSS at `eps`, eq36's 1.5 N m budget, sinusoids
/// for a tracking law), 1 s at accuracy 1e-6, output every 10 ms.  Realistic: the
/// verification's tier (sampled, here at 1 kHz, torque limits) with exact sensors: the
/// cases time the loop and the laws, not the sensor models.
verify::RunSetup throughputSetup(const model::Morphology& morph, control::LawId id, Tier tier,
                                 sim::IntegratorKind ik, double eps) {
  verify::RunSpec spec;
  spec.law = id;
  spec.tier = tier;
  if (tier == Tier::realistic) spec.rate_hz = 1000;
  spec.eps = eps;
  spec.pss_budget = bench::lawParams(id, morph.jointCount()).pss.budget;
  if (control::lawInfo(id).tracking) spec.reference = bench::sinusoids(morph);
  spec.integrator = ik;
  spec.duration = 1.0;
  spec.output_interval = 0.01;
  spec.accuracy = 1e-6;
  spec.max_wall_seconds = kSimWallCap;
  // An explicit integrator in continuous mode with a PSS law crawls (steps of ~0.1 us:
  // the regularized PSS acts as a damping of |σ|/ε², see README): the budget is checked
  // after every output interval, so sample it finely and give it less time.
  if (tier == Tier::ideal && ik != sim::IntegratorKind::cpodes && control::lawInfo(id).has_pss) {
    spec.output_interval = 1e-3;
    spec.max_wall_seconds = kStalledWallCap;
  }
  verify::RunSetup setup = verify::runSetup(spec, morph.jointCount());
  setup.host.sensing = false;  // exact sensors
  return setup;
}

/// Times `setup`'s run, once per iteration (from the perturbed stance start, seed 1, when
/// `perturbed`): counters sim_s_per_wall_s, t_end, finished, steps and the residuals of the
/// run; `label`, with where the run stopped if it did.
void timeRuns(benchmark::State& st, const model::Morphology& morph, const verify::RunSetup& setup,
              control::LawId law, bool perturbed, std::string label) {
  sim::RunResult r;
  Residuals res(law);
  for (auto _ : st) {
    sim::Simulation simulation(morph, setup.host, setup.sim);
    if (perturbed) bench::perturbStance(simulation.model(), simulation.initialState(), 1, 0.02, 0.2);
    res = Residuals(law);
    r = simulation.run([&](const sim::Sample& s) { res.add(s); });
    st.SetIterationTime(r.wall_seconds);
  }
  st.counters["sim_s_per_wall_s"] = r.realTimeFactor();
  st.counters["t_end"] = r.t_end;
  st.counters["finished"] = r.finished ? 1 : 0;
  st.counters["steps"] = static_cast<double>(r.steps);
  res.report(st, setup.sim.accuracy);
  if (!r.finished) label += ", STOPPED at t = " + std::to_string(r.t_end) + ": " + r.stop_reason;
  st.SetLabel(label);
}

void simCase(benchmark::State& st, control::LawId id, Tier tier, sim::IntegratorKind ik,
             double eps = 1e-2) {
  const model::Morphology morph = bench::morphologyWithLegs(4);
  std::string label = tier == Tier::ideal ? "continuous" : "sampled 1 kHz, torque limits, exact sensors";
  if (eps != 1e-2) label += ", eps " + std::to_string(eps).substr(0, 4);
  if (control::lawInfo(id).tracking) label += ", sinusoids";
  timeRuns(st, morph, throughputSetup(morph, id, tier, ik, eps), id, true, label);
}

// Trajectory output: the same run without and with the CSV written as `walker simulate
// --out` writes it (sim::CsvWriter into an io::AtomicFile in the temp directory, checked
// after every row, committed: flushed, synced, renamed), side by side, `pairs` times.
// Counters (medians over the pairs): out_share = time in CsvWriter::write and the commit /
// wall of the run with output (commit_share: the commit's part of it); wall_ratio = wall
// with output / wall without.
void outCase(benchmark::State& st, control::LawId id, Tier tier, sim::IntegratorKind ik, int pairs) {
  const model::Morphology morph = bench::morphologyWithLegs(4);
  const verify::RunSetup setup = throughputSetup(morph, id, tier, ik, 1e-2);
  const sim::SimOptions& so = setup.sim;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("walker-bench-out-" + std::to_string(::getpid()) + ".csv");
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  std::vector<double> share, commit_share, ratio, rtf_with, rtf_without;
  sim::RunResult r;
  Residuals res(id);
  std::uintmax_t bytes = 0;
  for (auto _ : st) {
    double wall_with_total = 0;
    for (int pair = 0; pair < pairs; ++pair) {
      double wall[2] = {0, 0}, writing = 0, committing = 0;
      for (int with = 0; with < 2; ++with) {
        sim::Simulation simulation(morph, setup.host, so);
        bench::perturbStance(simulation.model(), simulation.initialState(), 1, 0.02, 0.2);
        std::unique_ptr<io::AtomicFile> file;
        std::unique_ptr<sim::CsvWriter> csv;
        if (with) {
          file = std::make_unique<io::AtomicFile>(path);
          csv = std::make_unique<sim::CsvWriter>(file->stream(), simulation.model(),
                                                 simulation.host().options().law.id);
        }
        res = Residuals(id);
        r = simulation.run([&](const sim::Sample& s) {
          res.add(s);
          if (csv && file->good()) {
            const auto t0 = Clock::now();
            csv->write(s);
            file->good();
            writing += seconds(Clock::now() - t0);
          }
        });
        wall[with] = r.wall_seconds;
        if (file) {
          const auto t0 = Clock::now();
          file->commit();
          const double c = seconds(Clock::now() - t0);
          writing += c, committing = c, wall[with] += c;
          bytes = std::filesystem::file_size(path);
          std::filesystem::remove(path);
        }
      }
      share.push_back(writing / wall[1]);
      commit_share.push_back(committing / wall[1]);
      ratio.push_back(wall[1] / wall[0]);
      rtf_without.push_back(r.t_end / wall[0]);
      rtf_with.push_back(r.t_end / wall[1]);
      wall_with_total += wall[1];
    }
    st.SetIterationTime(wall_with_total / pairs);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? NAN : v[v.size() / 2];
  };
  st.counters["out_share"] = median(share);
  st.counters["out_share_max"] = maxOf(share);
  st.counters["commit_share"] = median(commit_share);
  st.counters["wall_ratio"] = median(ratio);
  st.counters["sim_s_per_wall_s"] = median(rtf_with);
  st.counters["sim_s_per_wall_s_no_out"] = median(rtf_without);
  st.counters["csv_MB"] = static_cast<double>(bytes) / 1e6;
  st.counters["finished"] = r.finished ? 1 : 0;
  res.report(st, so.accuracy);
  st.SetLabel(std::string(tier == Tier::ideal ? "continuous" : "sampled 1 kHz, torque limits") +
              ", CSV every 10 ms vs none, " + std::to_string(pairs) + " pairs");
}

// Issue 22's guards, `walker simulate` as the command line runs it (its options built by
// verify::runSetup as the command line builds them), 1 run each:
// - stand: exactly `walker simulate --morphology arachnid --law pd --duration 20`
//   (continuous, CPodes at 1e-6, output every 10 ms, from the standing state: no
//   perturbation).  81a9628 made CPodes stop at every output instant (8029 steps instead
//   of 1054); its figure is in benchmarks/figures.json, which benchmarks/compare.py checks
//   (README, "Issue 22").
// - fast: `walker simulate --fast --law <id> --duration 1`: verify::kFast (sampled at 1 kHz,
//   first-order Euler at a fixed 1/3 ms step, chosen from the work-precision study), default gains, from
//   the perturbed stance start of the other sim/ cases.
void commandCase(benchmark::State& st, control::LawId law, bool fast) {
  const model::Morphology morph = model::preset("arachnid");
  verify::RunSpec spec;  // the command line's defaults
  spec.law = law;
  spec.duration = fast ? 1 : 20;
  spec.max_wall_seconds = kSimWallCap;
  if (fast) verify::applyFast(spec);
  timeRuns(st, morph, verify::runSetup(spec, morph.jointCount()), law, fast,
           fast ? "walker simulate --fast (" + verify::fastText() + "), perturbed stance, 1 s"
                : "continuous, standing start, 20 s (walker simulate --law pd --duration 20)");
}

// Realistic-tier walking: law (36) on the crawl gait, sampled at 1 kHz, sensors with the
// encoder-only GAF, actuator limits, the walking gains; 1 s from the posture.
void walkCase(benchmark::State& st, sim::IntegratorKind ik) {
  const model::Morphology morph = model::preset("arachnid");
  const int n = morph.jointCount();
  verify::RunSpec spec;
  spec.law = control::LawId::eq36;
  spec.tier = Tier::realistic;  // sampled, torque limits, sensors with the encoder GAF
  spec.rate_hz = 1000;
  control::Gains gains = control::Gains::defaults(n);
  gains.K_P.setConstant(8.0);
  gains.K_D.setConstant(0.1);
  spec.gains = gains;
  spec.pss_budget = bench::lawParams(spec.law, n).pss.budget;
  spec.reference = std::make_shared<control::CrawlGait>(model::gaitGeometry(morph));
  spec.duration = 1.5;  // past the gait's 1 s fade-in
  spec.integrator = ik;
  spec.max_wall_seconds = kSimWallCap;
  const verify::RunSetup setup = verify::runSetup(spec, n);
  const host::HostOptions& ho = setup.host;
  const sim::SimOptions& so = setup.sim;
  sim::RunResult r;
  verify::TrialChecks c;
  for (auto _ : st) {
    sim::Simulation simulation(morph, ho, so);
    std::vector<sim::Sample> samples;
    r = simulation.run([&](const sim::Sample& x) { samples.push_back(x); });
    verify::CheckOptions co;  // as walker simulate sets them
    co.accuracy = so.accuracy;
    co.law = simulation.host().options().law;
    co.mode = ho.mode;
    co.torque_limits = ho.torque_limits;
    co.robot_energy = simulation.model().gravityPotential(simulation.model().standingState());
    c = verify::runChecks(control::lawInfo(control::LawId::eq36), samples, co, false, false);
    st.SetIterationTime(r.wall_seconds);
  }
  st.counters["sim_s_per_wall_s"] = r.realTimeFactor();
  st.counters["finished"] = r.finished ? 1 : 0;
  st.counters["steps"] = static_cast<double>(r.steps);
  st.counters["physics_J"] = c.physics.worst;
  st.counters["closure_J"] = c.closure.worst;
  st.counters["closure_over_tol"] = c.closure.worst / c.closure.tol;
  st.SetLabel("crawl, sampled 1 kHz, encoder GAF, torque limits");
}

// Verification throughput: the ci suite, one stance and one drop trial per law (18 trials,
// no convergence study), on T threads; counter trials_per_s.
void verifyCase(benchmark::State& st, int threads) {
  verify::VerifyOptions o;
  o.suite = "ci";
  o.trials = 1;
  o.convergence = false;
  o.threads = threads;
  o.out_dir = (std::filesystem::temp_directory_path() / ("walker-bench-verify-" + std::to_string(threads))).string();
  double wall = 0;
  for (auto _ : st) {
    std::ostringstream sink;
    const auto t0 = std::chrono::steady_clock::now();
    verify::runVerify(o, sink);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.SetIterationTime(wall);
  }
  st.counters["trials_per_s"] = 18 / wall;
  st.SetLabel("ci suite, 1 trial per family, no convergence study");
}

}  // namespace

void registerThroughput() {
  using benchmark::RegisterBenchmark;
  for (control::LawId id : control::allLaws())
    for (Tier tier : {Tier::ideal, Tier::realistic})
      for (sim::IntegratorKind ik : {sim::IntegratorKind::cpodes, sim::IntegratorKind::rk_merson}) {
        // Every law in sampled mode with RK-Merson (issue 10: each within 2x PD's cost);
        // the other tiers and integrators for pd, eq22, eq27 only.
        const bool sampled_rk = tier == Tier::realistic && ik == sim::IntegratorKind::rk_merson;
        if (!sampled_rk && id != control::LawId::pd && id != control::LawId::eq22 &&
            id != control::LawId::eq27)
          continue;
        const std::string name = std::string("sim/") + control::toString(id) + "/" +
                                 verify::toString(tier) + "/" +
                                 sim::toString(ik);
        RegisterBenchmark(name.c_str(), [id, tier, ik](benchmark::State& st) { simCase(st, id, tier, ik); })
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime()
            ->Iterations(1)
            ->Repetitions(1);
      }
  // Fixed steps synchronised with the samples (4 per 1 kHz sample, step doubling): every
  // law in the sampled tier, beside the adaptive RK-Merson cases above.
  for (control::LawId id : control::allLaws())
    RegisterBenchmark((std::string("sim/") + control::toString(id) + "/realistic/rk-merson-fixed").c_str(),
                      [id](benchmark::State& st) {
                        simCase(st, id, Tier::realistic, sim::IntegratorKind::rk_merson_fixed);
                      })
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(1)
        ->Repetitions(1);
  // Output cost: the fastest run (where writing weighs most) and a sampled one.
  for (auto [id, tier, ik, pairs] :
       {std::tuple{control::LawId::pd, Tier::ideal, sim::IntegratorKind::cpodes, 5},
        std::tuple{control::LawId::eq22, Tier::realistic, sim::IntegratorKind::rk_merson, 2}}) {
    const std::string name = std::string("sim/") + control::toString(id) + "/" +
                             verify::toString(tier) + "/" +
                             sim::toString(ik) + "/out";
    RegisterBenchmark(name.c_str(), [id = id, tier = tier, ik = ik, pairs = pairs](benchmark::State& st) {
      outCase(st, id, tier, ik, pairs);
    })->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1)->Repetitions(1);
  }
  // Issue 22's guard (benchmarks/compare.py): walker simulate's 20 s pd stand.
  RegisterBenchmark("sim/pd/ideal/cpodes/stand-20s",
                    [](benchmark::State& st) { commandCase(st, control::LawId::pd, false); })
      ->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1)->Repetitions(1);
  for (control::LawId id : {control::LawId::pd, control::LawId::eq22})
    RegisterBenchmark((std::string("sim/") + control::toString(id) + "/fast").c_str(),
                      [id](benchmark::State& st) { commandCase(st, id, true); })
        ->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1)->Repetitions(1);
  for (sim::IntegratorKind ik : {sim::IntegratorKind::rk_merson, sim::IntegratorKind::rk_merson_fixed})
    benchmark::RegisterBenchmark(
        (std::string("sim/eq36/realistic-walk/") + sim::toString(ik)).c_str(),
        [ik](benchmark::State& st) { walkCase(st, ik); })
        ->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1)->Repetitions(1);
  for (int threads : {1, 2})
    benchmark::RegisterBenchmark(("verify/ci-subset/threads:" + std::to_string(threads)).c_str(),
                                 [threads](benchmark::State& st) { verifyCase(st, threads); })
        ->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1)->Repetitions(1);
  // The suggestion of the profile (README): ε = 0.1 instead of 1e-2, same Π on stance.
  for (control::LawId id : {control::LawId::eq22, control::LawId::eq27})
    RegisterBenchmark((std::string("sim/") + control::toString(id) + "/ideal-eps0.1/cpodes").c_str(),
                      [id](benchmark::State& st) {
                        simCase(st, id, Tier::ideal, sim::IntegratorKind::cpodes, 0.1);
                      })
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(1)
        ->Repetitions(1);
}

}  // namespace walker::bench
