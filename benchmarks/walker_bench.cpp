// walker-bench: controller loop timing, hosted measurement, simulation throughput and
// growth with n (Google Benchmark).  See benchmarks/README.md for the cases, the targets
// and the latest results.
//
//   walker-bench                              console table, then a summary with the
//                                             growth exponents and the targets
//   walker-bench --benchmark_format=json      JSON on stdout (the summary goes to stderr)
//   walker-bench --benchmark_filter=law/      any subset
//
// Every input is prepared before timing: hosted walkers are warmed to a realistic state
// (bench_support.hpp) and each batch starts from a copy of that snapshot.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <unistd.h>

#include <walker/benchmarks/bench_support.hpp>
#include <walker/benchmarks/work_precision.hpp>
#include <walker/controller/gait.hpp>
#include <walker/io/files.hpp>
#include <walker/model/gait_geometry.hpp>
#include <walker/tests/support/alloc_count.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/simulation/run_spec.hpp>

using namespace walker;
using bench::Walker;
using SimTK::Stage;

namespace {

constexpr int kLegCounts[] = {4, 6, 8, 12};  // n = 14, 20, 26, 38
constexpr int kRepetitions = 10;
constexpr double kMinTime = 0.05;            // [s] per repetition of a micro-benchmark
constexpr double kSimWallCap = 30.0;         // [s] wall budget of one throughput run
constexpr double kStalledWallCap = 10.0;     // [s] the same for a case known to crawl

double maxOf(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

benchmark::internal::Benchmark* micro(benchmark::internal::Benchmark* b, benchmark::TimeUnit unit) {
  return b->Unit(unit)
      ->MinTime(kMinTime)
      ->Repetitions(kRepetitions)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("max", maxOf);
}

std::string legsName(int legs) { return "legs:" + std::to_string(legs); }

// ---------------------------------------------------------------------------------------
// Pure law evaluation on a realistic measurement (host.measurement of the warm State).

void lawCase(benchmark::State& st, control::LawId id, int legs) {
  const Walker& w = bench::walker(legs);
  const control::Measurement m = w.host->measurement(w.warm);  // a copy, made before timing
  const control::LawParams p = bench::lawParams(id, w.n);
  control::validate(p, w.n);
  const control::LawState ls;
  control::Evaluation out(w.n);
  control::evaluate(p, m, ls, out);
  long allocs = 0;
  {
    testing::alloc_count::Scope scope;
    for (auto _ : st) {
      control::evaluate(p, m, ls, out);
      benchmark::DoNotOptimize(out.tau.data());
      benchmark::ClobberMemory();
    }
    allocs = scope.allocations();
  }
  st.counters["n"] = w.n;
  st.counters["allocs_per_eval"] = static_cast<double>(allocs) / st.iterations();
}

// ---------------------------------------------------------------------------------------
// Hosted measurement: the host's O(n) operators against the naive dense way.

void hostMeasureCase(benchmark::State& st, int legs) {
  const Walker& w = bench::walker(legs);
  const SimTK::State s = bench::restore(w.model->system(), w.warm);  // restored snapshot
  control::Measurement m(w.n, w.model->footCount());
  w.host->fillMeasurement(s, m);
  long allocs = 0;
  {
    testing::alloc_count::Scope scope;
    for (auto _ : st) {
      w.host->fillMeasurement(s, m);
      benchmark::DoNotOptimize(m.JcT_fg.data());
      benchmark::ClobberMemory();
    }
    allocs = scope.allocations();
  }
  st.counters["n"] = w.n;
  st.counters["allocs_per_call"] = static_cast<double>(allocs) / st.iterations();
  st.counters["feet_in_contact"] = w.feet_in_contact;
}

/// Median time per call [ns] of f over `rounds` batches of `calls`.
template <class F>
double medianNs(F&& f, int rounds, int calls) {
  std::vector<double> t;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int c = 0; c < calls; ++c) f();
    t.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / calls);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void naiveMeasureCase(benchmark::State& st, int legs) {
  const Walker& w = bench::walker(legs);
  const SimTK::State s = bench::restore(w.model->system(), w.warm);
  control::Measurement host_m(w.n, w.model->footCount()), m(w.n, w.model->footCount());
  bench::NaiveScratch scratch;
  w.host->fillMeasurement(s, host_m);
  bench::naiveMeasurement(w.host->system(), nullptr, s, m, scratch);
  const double diff = bench::maxDifference(host_m, m);
  if (!(diff < 1e-9)) {
    st.SkipWithError(("naive and host measurements differ by " + std::to_string(diff)).c_str());
    return;
  }
  // The ratio, measured here with both interleaved (the summary also gives the ratio of
  // the two benchmarks' medians).
  double host_ns = 0, naive_ns = 0;
  {
    std::vector<double> h, nv;
    for (int r = 0; r < 5; ++r) {
      h.push_back(medianNs([&] { w.host->fillMeasurement(s, host_m); }, 3, 200));
      nv.push_back(medianNs([&] { bench::naiveMeasurement(w.host->system(), nullptr, s, m, scratch); }, 3, 50));
    }
    std::sort(h.begin(), h.end());
    std::sort(nv.begin(), nv.end());
    host_ns = h[2], naive_ns = nv[2];
  }
  for (auto _ : st) {
    bench::naiveMeasurement(w.host->system(), nullptr, s, m, scratch);
    benchmark::DoNotOptimize(m.JcT_fg.data());
    benchmark::ClobberMemory();
  }
  st.counters["n"] = w.n;
  st.counters["max_diff_vs_host"] = diff;
  st.counters["naive_over_host"] = naive_ns / host_ns;
}

// The parts of the host's measurement (controller/simbody/host.cpp, fillInto), each
// repeated here with the same Simbody calls, to see where its time goes and which parts
// a law that does not read them could skip.
enum class Part { mass_center, multiply_by_m, jacobian_transpose, contact_forces,
                  foot_kinematics, com_spread, fill_scratch };
const char* toString(Part p) {
  switch (p) {
    case Part::mass_center: return "mass_center";
    case Part::multiply_by_m: return "multiplyByM";
    case Part::jacobian_transpose: return "jacobianTranspose";
    case Part::contact_forces: return "contact_forces";
    case Part::foot_kinematics: return "foot_kinematics";
    case Part::com_spread: return "com_spread";
    case Part::fill_scratch: return "scratch_vectors";
  }
  return "?";
}

void partCase(benchmark::State& st, Part part, int legs) {
  using SimTK::SpatialVec;
  using SimTK::Vec3;
  const Walker& w = bench::walker(legs);
  const SimTK::State s = bench::restore(w.model->system(), w.warm);
  const SimTK::SimbodyMatterSubsystem& matter = w.model->matter();
  const auto& feet = w.model->feet();
  const int nb = matter.getNumBodies(), nu = w.model->nu(), nf = w.model->footCount();
  SimTK::Vector_<SpatialVec> F(nb, SpatialVec(Vec3(0), Vec3(0)));
  SimTK::Vector gen(nu), Ms(nu);
  for (int i = 0; i < nf; ++i) F[feet[i].body] = SpatialVec(Vec3(0.001, 0, 0), Vec3(0, 0, 3));
  double sink = 0;
  auto once = [&] {
    switch (part) {
      case Part::mass_center: {
        const Vec3 p = matter.calcSystemMassCenterLocationInGround(s);
        const Vec3 v = matter.calcSystemMassCenterVelocityInGround(s);
        sink += p[2] + v[2];
        break;
      }
      case Part::multiply_by_m:
        matter.multiplyByM(s, w.model->s_z(), Ms);
        sink += Ms[0];
        break;
      case Part::jacobian_transpose:
        matter.multiplyBySystemJacobianTranspose(s, F, gen);
        sink += gen[0];
        break;
      case Part::contact_forces: {
        const SimTK::CompliantContactSubsystem& contact = w.model->contact();
        const SimTK::ContactTrackerSubsystem& tracker = w.model->tracker();
        for (int k = 0; k < contact.getNumContactForces(s); ++k) {
          const SimTK::ContactForce& cf = contact.getContactForce(s, k);
          const SimTK::Contact& ct = tracker.getActiveContacts(s).getContactById(cf.getContactId());
          const SimTK::MobilizedBodyIndex b =
              tracker.getMobilizedBody(ct.getSurface2()).getMobilizedBodyIndex();
          sink += cf.getForceOnSurface2()[1][2] + cf.getContactPoint()[0] + int(b);
        }
        break;
      }
      case Part::foot_kinematics:
        for (int i = 0; i < nf; ++i) {
          const SimTK::MobilizedBody& b = matter.getMobilizedBody(feet[i].body);
          const Vec3 p = b.findStationLocationInGround(s, feet[i].centre_B) - Vec3(0, 0, feet[i].radius);
          const Vec3 v = b.findStationVelocityInGround(s, b.findStationAtGroundPoint(s, p));
          sink += v[0] + (p - b.getBodyOriginLocation(s))[1];
        }
        break;
      case Part::com_spread:
        for (SimTK::MobilizedBodyIndex bi(1); bi < nb; ++bi) {
          const SimTK::MobilizedBody& b = matter.getMobilizedBody(bi);
          const Vec3 r = b.findMassCenterLocationInGround(s) - b.getBodyOriginLocation(s);
          sink += b.getBodyMass(s) * r[0];
        }
        break;
      case Part::fill_scratch: {  // what ControllerHost::fillMeasurement allocates per call
        SimTK::Vector_<SpatialVec> F2(nb);
        SimTK::Vector g2(nu), M2(nu);
        sink += F2.size() + g2.size() + M2.size();
        break;
      }
    }
  };
  once();
  long allocs = 0;
  {
    testing::alloc_count::Scope scope;
    for (auto _ : st) {
      once();
      benchmark::ClobberMemory();
    }
    allocs = scope.allocations();
  }
  benchmark::DoNotOptimize(sink);
  st.counters["n"] = w.n;
  st.counters["allocs_per_call"] = static_cast<double>(allocs) / st.iterations();
}

// ---------------------------------------------------------------------------------------
// One control step: the velocity stage invalidated (as when the integrator changes u)
// and the State realized to Dynamics: kinematics at velocity, contact forces, gravity,
// and (hosted) measure + law + apply + ledger integrands.  "bare" is the System without
// the host.  The "stage" variants invalidate Position and realize Acceleration: the
// whole derivative evaluation an integrator stage pays for.

void stepCase(benchmark::State& st, int legs, bool hosted, Stage invalidate, Stage target) {
  const Walker& w = bench::walker(legs);
  const SimTK::MultibodySystem& sys = hosted ? w.model->system() : w.bare->system();
  SimTK::State s = bench::restore(sys, hosted ? w.warm : w.warm_bare);  // restored snapshot
  sys.realize(s, target);
  long allocs = 0;
  {
    testing::alloc_count::Scope scope;
    for (auto _ : st) {
      s.invalidateAllCacheAtOrAbove(invalidate);
      sys.realize(s, target);
      benchmark::ClobberMemory();
    }
    allocs = scope.allocations();
  }
  st.counters["n"] = w.n;
  st.counters["allocs_per_step"] = static_cast<double>(allocs) / st.iterations();
}

// ---------------------------------------------------------------------------------------
// Simulation throughput: simulated seconds per wall second, with the closure and the
// physics balance residuals beside it.

enum class Tier { ideal, realistic };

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

/// The host and run options of a throughput case (see the README's cases).
std::pair<host::HostOptions, sim::SimOptions> simSetup(const model::Morphology& morph,
                                                       control::LawId id, Tier tier,
                                                       sim::IntegratorKind ik, double eps) {
  const int n = morph.jointCount();
  host::HostOptions ho;
  ho.law = bench::lawParams(id, n);
  ho.law.pss.eps = eps;
  const bool tracking = control::lawInfo(id).tracking;
  if (tracking) ho.reference = bench::sinusoids(morph);
  if (tier == Tier::realistic) {
    ho.mode = host::Mode::sampled;
    ho.rate_hz = 1000;
    ho.torque_limits = true;
  }
  sim::SimOptions so;
  so.duration = 1.0;
  so.output_interval = 0.01;
  so.accuracy = 1e-6;
  so.integrator = ik;
  so.max_wall_seconds = kSimWallCap;
  // An explicit integrator in continuous mode with a PSS law crawls (steps of ~0.1 us:
  // the regularized PSS acts as a damping of |σ|/ε², see README): the budget is checked
  // after every output interval, so sample it finely and give it less time.
  if (tier == Tier::ideal && ik != sim::IntegratorKind::cpodes && control::lawInfo(id).has_pss) {
    so.output_interval = 1e-3;
    so.max_wall_seconds = kStalledWallCap;
  }
  return {ho, so};
}

void simCase(benchmark::State& st, control::LawId id, Tier tier, sim::IntegratorKind ik,
             double eps = 1e-2) {
  const model::Morphology morph = bench::morphologyWithLegs(4);
  const auto [ho, so] = simSetup(morph, id, tier, ik, eps);
  const bool tracking = control::lawInfo(id).tracking;
  sim::RunResult r;
  Residuals res(id);
  for (auto _ : st) {
    sim::Simulation simulation(morph, ho, so);
    bench::perturbStance(simulation.model(), simulation.initialState(), 1, 0.02, 0.2);
    res = Residuals(id);
    r = simulation.run([&](const sim::Sample& s) { res.add(s); });
    st.SetIterationTime(r.wall_seconds);
  }
  st.counters["sim_s_per_wall_s"] = r.realTimeFactor();
  st.counters["t_end"] = r.t_end;
  st.counters["finished"] = r.finished ? 1 : 0;
  st.counters["steps"] = static_cast<double>(r.steps);
  res.report(st, so.accuracy);
  std::string label = tier == Tier::ideal ? "continuous" : "sampled 1 kHz, torque limits, exact sensors";
  if (eps != 1e-2) label += ", eps " + std::to_string(eps).substr(0, 4);
  if (tracking) label += ", sinusoids";
  if (!r.finished) label += ", STOPPED at t = " + std::to_string(r.t_end) + ": " + r.stop_reason;
  st.SetLabel(label);
}

// Trajectory output: the same run without and with the CSV written as `walker simulate
// --out` writes it (sim::CsvWriter into an io::AtomicFile in the temp directory, checked
// after every row, committed: flushed, synced, renamed), side by side, `pairs` times.
// Counters (medians over the pairs): out_share = time in CsvWriter::write and the commit /
// wall of the run with output (commit_share: the commit's part of it); wall_ratio = wall
// with output / wall without.
void outCase(benchmark::State& st, control::LawId id, Tier tier, sim::IntegratorKind ik, int pairs) {
  const model::Morphology morph = bench::morphologyWithLegs(4);
  const auto [ho, so] = simSetup(morph, id, tier, ik, 1e-2);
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
        sim::Simulation simulation(morph, ho, so);
        bench::perturbStance(simulation.model(), simulation.initialState(), 1, 0.02, 0.2);
        std::unique_ptr<io::AtomicFile> file;
        std::unique_ptr<sim::CsvWriter> csv;
        if (with) {
          file = std::make_unique<io::AtomicFile>(path);
          csv = std::make_unique<sim::CsvWriter>(file->stream(), simulation.model());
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

// Issue 22's guard: exactly `walker simulate --morphology arachnid --law pd --duration 20`
// (continuous, CPodes at 1e-6, output every 10 ms, from the standing state: no
// perturbation), its options built by verify::runSetup as the command line builds them.
// 81a9628 made CPodes stop at every output instant (8029 steps instead of 1054); its
// figure is in benchmarks/figures.json, which benchmarks/compare.py checks (README,
// "Issue 22").
void standCase(benchmark::State& st) {
  const model::Morphology morph = model::preset("arachnid");
  verify::RunSpec spec;  // the command line's defaults
  spec.law = control::LawId::pd;
  spec.duration = 20;
  verify::RunSetup setup = verify::runSetup(spec, morph.jointCount());
  setup.sim.max_wall_seconds = kSimWallCap;
  sim::RunResult r;
  Residuals res(spec.law);
  for (auto _ : st) {
    sim::Simulation simulation(morph, setup.host, setup.sim);
    res = Residuals(spec.law);
    r = simulation.run([&](const sim::Sample& s) { res.add(s); });
    st.SetIterationTime(r.wall_seconds);
  }
  st.counters["sim_s_per_wall_s"] = r.realTimeFactor();
  st.counters["t_end"] = r.t_end;
  st.counters["finished"] = r.finished ? 1 : 0;
  st.counters["steps"] = static_cast<double>(r.steps);
  res.report(st, setup.sim.accuracy);
  std::string label = "continuous, standing start, 20 s (walker simulate --law pd --duration 20)";
  if (!r.finished) label += ", STOPPED at t = " + std::to_string(r.t_end) + ": " + r.stop_reason;
  st.SetLabel(label);
}

// Issue 22's `walker simulate --fast --law <id> --duration 1`: sampled at 1 kHz, RK-Merson
// at accuracy 1e-2 (the preset of apps/walker.cpp, chosen from the work-precision study),
// default gains, from the perturbed stance start of the other sim/ cases; 1 run.
void fastCase(benchmark::State& st, control::LawId law) {
  const model::Morphology morph = model::preset("arachnid");
  verify::RunSpec spec;
  spec.law = law;
  spec.mode = host::Mode::sampled;
  spec.rate_hz = 1000;
  spec.integrator = sim::IntegratorKind::rk_merson;
  spec.accuracy = 1e-2;
  spec.duration = 1;
  verify::RunSetup setup = verify::runSetup(spec, morph.jointCount());
  setup.sim.max_wall_seconds = kSimWallCap;
  sim::RunResult r;
  Residuals res(spec.law);
  for (auto _ : st) {
    sim::Simulation simulation(morph, setup.host, setup.sim);
    bench::perturbStance(simulation.model(), simulation.initialState(), 1, 0.02, 0.2);
    res = Residuals(spec.law);
    r = simulation.run([&](const sim::Sample& s) { res.add(s); });
    st.SetIterationTime(r.wall_seconds);
  }
  st.counters["sim_s_per_wall_s"] = r.realTimeFactor();
  st.counters["finished"] = r.finished ? 1 : 0;
  st.counters["steps"] = static_cast<double>(r.steps);
  res.report(st, setup.sim.accuracy);
  std::string label = "walker simulate --fast (sampled 1 kHz, rk-merson 1e-2), perturbed stance, 1 s";
  if (!r.finished) label += ", STOPPED at t = " + std::to_string(r.t_end) + ": " + r.stop_reason;
  st.SetLabel(label);
}

// Realistic-tier walking: law (36) on the crawl gait, sampled at 1 kHz, sensors with the
// encoder-only GAF, actuator limits, the walking gains; 1 s from the posture.
void walkCase(benchmark::State& st, sim::IntegratorKind ik) {
  const model::Morphology morph = model::preset("arachnid");
  const int n = morph.jointCount();
  host::HostOptions ho;
  ho.law = bench::lawParams(control::LawId::eq36, n);
  ho.law.gains.K_P.setConstant(8.0);
  ho.law.gains.K_D.setConstant(0.1);
  ho.reference = std::make_shared<control::CrawlGait>(model::gaitGeometry(morph));
  ho.mode = host::Mode::sampled;
  ho.rate_hz = 1000;
  ho.torque_limits = true;
  ho.sensing = true;
  sim::SimOptions so;
  so.duration = 1.5;  // past the gait's 1 s fade-in
  so.integrator = ik;
  so.max_wall_seconds = kSimWallCap;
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

void registerAll() {
  using benchmark::RegisterBenchmark;
  for (control::LawId id : control::allLaws())
    for (int legs : kLegCounts)
      micro(RegisterBenchmark(
                ("law/" + std::string(control::toString(id)) + "/" + legsName(legs)).c_str(),
                [id, legs](benchmark::State& st) { lawCase(st, id, legs); }),
            benchmark::kNanosecond);
  for (int legs : kLegCounts) {
    micro(RegisterBenchmark(("measure/host/" + legsName(legs)).c_str(),
                            [legs](benchmark::State& st) { hostMeasureCase(st, legs); }),
          benchmark::kMicrosecond);
    micro(RegisterBenchmark(("measure/naive/" + legsName(legs)).c_str(),
                            [legs](benchmark::State& st) { naiveMeasureCase(st, legs); }),
          benchmark::kMicrosecond);
  }
  for (Part part : {Part::mass_center, Part::multiply_by_m, Part::jacobian_transpose,
                    Part::contact_forces, Part::foot_kinematics, Part::com_spread, Part::fill_scratch})
    for (int legs : {4, 12})
      micro(RegisterBenchmark(("part/" + std::string(toString(part)) + "/" + legsName(legs)).c_str(),
                              [part, legs](benchmark::State& st) { partCase(st, part, legs); }),
            benchmark::kMicrosecond);
  for (int legs : kLegCounts)
    for (bool hosted : {true, false}) {
      const std::string who = hosted ? "hosted/" : "bare/";
      micro(RegisterBenchmark(("step/" + who + legsName(legs)).c_str(),
                              [legs, hosted](benchmark::State& st) {
                                stepCase(st, legs, hosted, Stage::Velocity, Stage::Dynamics);
                              }),
            benchmark::kMicrosecond);
      micro(RegisterBenchmark(("stage/" + who + legsName(legs)).c_str(),
                              [legs, hosted](benchmark::State& st) {
                                stepCase(st, legs, hosted, Stage::Position, Stage::Acceleration);
                              }),
            benchmark::kMicrosecond);
    }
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
                                 (tier == Tier::ideal ? "ideal" : "realistic") + "/" +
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
                             (tier == Tier::ideal ? "ideal" : "realistic") + "/" +
                             sim::toString(ik) + "/out";
    RegisterBenchmark(name.c_str(), [id = id, tier = tier, ik = ik, pairs = pairs](benchmark::State& st) {
      outCase(st, id, tier, ik, pairs);
    })->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1)->Repetitions(1);
  }
  // Issue 22's guard (benchmarks/compare.py): walker simulate's 20 s pd stand.
  RegisterBenchmark("sim/pd/ideal/cpodes/stand-20s", standCase)
      ->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1)->Repetitions(1);
  for (control::LawId id : {control::LawId::pd, control::LawId::eq22})
    RegisterBenchmark((std::string("sim/") + control::toString(id) + "/fast").c_str(),
                      [id](benchmark::State& st) { fastCase(st, id); })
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

// ---------------------------------------------------------------------------------------
// Reporting: the display reporter chosen by --benchmark_format, wrapped to collect the
// results for the summary printed after the run.

struct Result {
  double median_ns = NAN, max_ns = NAN;
  std::map<std::string, double> counters;  // medians (or the single run's values)
  std::map<std::string, double> counters_max;
  std::string label;
  bool error = false;
};

class Collector : public benchmark::BenchmarkReporter {
 public:
  explicit Collector(benchmark::BenchmarkReporter* inner) : inner_(inner) {}
  bool ReportContext(const Context& c) override { return inner_->ReportContext(c); }
  void ReportRuns(const std::vector<Run>& runs) override {
    inner_->ReportRuns(runs);
    for (const Run& r : runs) {
      const std::string name = r.run_name.function_name;
      Result& res = results_[name];
      if (order_.empty() || order_.back() != name) order_.push_back(name);
      if (r.error_occurred) {
        res.error = true;
        res.label = r.error_message;
        continue;
      }
      // Micro-benchmarks: CPU time (single-threaded; on this shared machine wall time
      // also counts other processes' time slices).  Throughput: the manual wall time.
      const bool wall = name.rfind("sim/", 0) == 0;
      const double ns = (wall ? r.GetAdjustedRealTime() : r.GetAdjustedCPUTime()) * toNs(r.time_unit);
      const bool single = r.run_type == Run::RT_Iteration;
      if (single || r.aggregate_name == "median") {
        res.median_ns = ns;
        for (const auto& [k, c] : r.counters) res.counters[k] = c.value;
        res.label = r.report_label;
      }
      if (single || r.aggregate_name == "max") {
        res.max_ns = ns;
        for (const auto& [k, c] : r.counters) res.counters_max[k] = c.value;
      }
    }
  }
  void Finalize() override { inner_->Finalize(); }
  bool machineReadable() const {
    return dynamic_cast<benchmark::ConsoleReporter*>(inner_) == nullptr;
  }
  const std::map<std::string, Result>& results() const { return results_; }
  const std::vector<std::string>& order() const { return order_; }

 private:
  static double toNs(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1;
      case benchmark::kMicrosecond: return 1e3;
      case benchmark::kMillisecond: return 1e6;
      case benchmark::kSecond: return 1e9;
    }
    return 1;
  }
  benchmark::BenchmarkReporter* inner_;  // the library's default reporter (not owned)
  std::map<std::string, Result> results_;
  std::vector<std::string> order_;
};

std::string fmtTime(double ns) {
  if (!std::isfinite(ns)) return "-";
  std::ostringstream os;
  os << std::setprecision(3);
  if (ns < 1e3) os << ns << " ns";
  else if (ns < 1e6) os << ns / 1e3 << " us";
  else if (ns < 1e9) os << ns / 1e6 << " ms";
  else os << ns / 1e9 << " s";
  return os.str();
}

/// Least-squares slope of log t against log n.
double fitExponent(const std::vector<std::pair<double, double>>& nt) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double k = static_cast<double>(nt.size());
  for (auto [n, t] : nt) {
    const double x = std::log(n), y = std::log(t);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

void summary(const Collector& c, std::ostream& out) {
  const auto& R = c.results();
  auto get = [&](const std::string& name) -> const Result* {
    auto it = R.find(name);
    return it == R.end() || it->second.error ? nullptr : &it->second;
  };
  out << "\n==== walker-bench summary: median, max of " << kRepetitions
      << " repetitions of CPU time (sim/: wall time of 1 run) ====\n";
  out << "machine: " << std::thread::hardware_concurrency() << " cores, " << bench::cpuModel()
      << ", Debian Simbody 3.7\n\n";
  out << std::left << std::setw(34) << "benchmark" << std::right << std::setw(12) << "median"
      << std::setw(12) << "max" << "  counters (median)\n";
  for (const std::string& name : c.order()) {
    const Result& r = R.at(name);
    out << std::left << std::setw(34) << name << std::right;
    if (r.error) {
      out << "  ERROR: " << r.label << "\n";
      continue;
    }
    out << std::setw(12) << fmtTime(r.median_ns) << std::setw(12) << fmtTime(r.max_ns) << "  ";
    for (const auto& [k, v] : r.counters) {
      if (k == "n" || k == "tol_J" || k == "t_end") continue;
      out << k << "=" << std::setprecision(3) << v << " ";
    }
    if (!r.label.empty()) out << "[" << r.label << "]";
    out << "\n";
  }

  // Growth with n.
  out << "\ngrowth with n (least squares of log t vs log n over legs 4, 6, 8, 12 = n 14..38):\n";
  std::map<std::string, double> exponents;
  std::vector<std::string> families;
  for (control::LawId id : control::allLaws()) families.push_back(std::string("law/") + control::toString(id));
  for (const char* f : {"measure/host", "measure/naive", "step/hosted", "step/bare", "stage/hosted", "stage/bare"})
    families.push_back(f);
  for (const std::string& fam : families) {
    std::vector<std::pair<double, double>> nt;
    std::ostringstream pts;
    for (int legs : kLegCounts)
      if (const Result* r = get(fam + "/" + legsName(legs))) {
        const double n = r->counters.count("n") ? r->counters.at("n") : 3 * legs + 2;
        nt.emplace_back(n, r->median_ns);
        pts << " n=" << n << ":" << fmtTime(r->median_ns);
      }
    if (nt.size() < 2) continue;
    const double e = fitExponent(nt);
    exponents[fam] = e;
    out << "  " << std::left << std::setw(16) << fam << std::right << " exponent "
        << std::fixed << std::setprecision(2) << e << std::defaultfloat << "  (" << pts.str() << " )\n";
  }
  out << "  naive/host measurement ratio (medians):";
  for (int legs : kLegCounts) {
    const Result *h = get("measure/host/" + legsName(legs)), *nv = get("measure/naive/" + legsName(legs));
    if (h && nv) out << " n=" << 3 * legs + 2 << ": " << std::setprecision(3) << nv->median_ns / h->median_ns << "x";
  }
  out << "\n";

  // Targets (benchmarks/README.md).
  out << "\ntargets:\n";
  auto verdict = [&](bool met, const std::string& what, const std::string& detail) {
    out << "  [" << (met ? "met " : "MISS") << "] " << what << ": " << detail << "\n";
  };
  {
    double worst = 0, worst_allocs = 0;
    std::string worst_law;
    bool any = false;
    for (control::LawId id : control::allLaws())
      if (const Result* r = get(std::string("law/") + control::toString(id) + "/legs:4")) {
        any = true;
        if (r->median_ns > worst) worst = r->median_ns, worst_law = control::toString(id);
        worst_allocs = std::max(worst_allocs, r->counters_max.count("allocs_per_eval")
                                                  ? r->counters_max.at("allocs_per_eval") : 0.0);
      }
    if (any) {
      std::ostringstream d;
      d << "slowest law " << worst_law << " " << fmtTime(worst) << " median (" << std::setprecision(2)
        << worst / 100.0 << "x the target); max allocations per evaluation " << worst_allocs;
      verdict(worst <= 100 && worst_allocs == 0, "pure law <= 100 ns median, 0 allocations, n = 14", d.str());
    }
  }
  if (const Result* h = get("measure/host/legs:4")) {
    const Result* nv = get("measure/naive/legs:4");
    std::ostringstream d;
    d << fmtTime(h->median_ns) << " median";
    if (nv) d << ", naive " << fmtTime(nv->median_ns) << " = " << std::setprecision(3)
              << nv->median_ns / h->median_ns << "x slower";
    verdict(h->median_ns <= 3000 && (!nv || nv->median_ns >= 5 * h->median_ns),
            "hosted measurement <= 3 us and >= 5x faster than naive (n = 14)", d.str());
  }
  for (const char* fam : {"law/eq27", "measure/host"})
    if (exponents.count(fam)) {
      std::ostringstream d;
      d << std::setprecision(3) << exponents[fam];
      verdict(exponents[fam] <= 1.2, std::string("growth exponent <= 1.2, ") + fam, d.str());
    }
  for (const char* integ : {"cpodes", "rk-merson"})
    if (const Result* r = get(std::string("sim/eq22/ideal/") + integ)) {
      const double f = r->counters.at("sim_s_per_wall_s");
      std::ostringstream d;
      d << std::setprecision(3) << f << "x real time" << (r->counters.at("finished") ? "" : " (did not finish)");
      verdict(f >= 1, std::string("continuous regularized PSS stance (eq22) >= 1x real time, ") + integ, d.str());
    }
  if (const Result* r = get("sim/eq22/ideal-eps0.1/cpodes")) {
    const double f = r->counters.at("sim_s_per_wall_s");
    std::ostringstream d;
    d << std::setprecision(3) << f << "x real time, Pi " << r->counters.at("Pi_J") << " J";
    verdict(f >= 1, "same with eps = 0.1 (suggested), cpodes", d.str());
  }
  for (const char* integ : {"cpodes", "rk-merson"})
    if (const Result* r = get(std::string("sim/eq27/realistic/") + integ)) {
      const double f = r->counters.at("sim_s_per_wall_s");
      std::ostringstream d;
      d << std::setprecision(3) << f << "x real time (sinusoid tracking standing in for walking; exact sensors)";
      verdict(f >= 5, std::string("realistic tier 1 kHz walking >= 5x real time, ") + integ, d.str());
    }

  // Issue 10's targets, each speed figure with the residuals of the same run.
  out << "\nissue 10 targets (speed, then physics balance and closure of the same run):\n";
  auto residuals = [](const Result& r) {
    std::ostringstream d;
    d << std::setprecision(2) << "; physics " << r.counters.at("physics_J") << " J";
    if (r.counters.count("closure_J"))
      d << ", closure " << r.counters.at("closure_J") << " J ("
        << r.counters.at("closure_over_tol") << " x tol)";
    else
      d << ", closure: none (no claim)";
    if (r.counters.count("finished") && !r.counters.at("finished")) d << ", DID NOT FINISH";
    return d.str();
  };
  auto speed = [&](const std::string& name, double target, const std::string& what) {
    const Result* r = get(name);
    if (!r) return;
    const double f = r->counters.at("sim_s_per_wall_s");
    std::ostringstream d;
    d << std::setprecision(3) << f << "x real time (" << name << ")" << residuals(*r);
    verdict(f >= target && (!r->counters.count("finished") || r->counters.at("finished")), what, d.str());
  };
  for (const std::string integ : {"rk-merson", "rk-merson-fixed"}) {
    speed("sim/eq22/realistic/" + integ, 5,
          "eq22, sampled 1 kHz, stance, sim/wall >= 5 (" + integ + ")");
    speed("sim/eq36/realistic-walk/" + integ, 5,
          "realistic crawl, eq36, 1 kHz, sim/wall >= 5 (" + integ + ")");
    if (const Result* pd = get("sim/pd/realistic/" + integ)) {
      const double pd_cost = 1 / pd->counters.at("sim_s_per_wall_s");
      double worst = 0;
      std::string worst_law;
      std::ostringstream all;
      for (control::LawId id : control::allLaws()) {
        if (id == control::LawId::pd) continue;
        const Result* r = get(std::string("sim/") + control::toString(id) + "/realistic/" + integ);
        if (!r) continue;
        const double ratio = (1 / r->counters.at("sim_s_per_wall_s")) / pd_cost;
        all << " " << control::toString(id) << " " << std::setprecision(3) << ratio << "x"
            << residuals(*r) << "\n     ";
        if (ratio > worst) worst = ratio, worst_law = control::toString(id);
      }
      std::ostringstream d;
      d << "worst " << worst_law << " " << std::setprecision(3) << worst
        << "x PD's wall per simulated s (pd " << pd->counters.at("sim_s_per_wall_s")
        << "x real time" << residuals(*pd) << "):\n     " << all.str();
      verdict(worst > 0 && worst <= 2, "every law, sampled 1 kHz, " + integ + ", <= 2x PD's cost",
              d.str());
    }
  }
  speed("sim/eq22/ideal/cpodes", 2, "continuous regularized eq22, sim/wall >= 2");
  // Issue 22: 07d4d56 ran it at about 21x real time, 81a9628 at 1-1.4x.
  speed("sim/pd/ideal/cpodes/stand-20s", 15,
        "issue 22: walker simulate's 20 s pd stand (continuous, cpodes), sim/wall >= 15");
  if (const Result* h = get("measure/host/legs:4")) {
    std::ostringstream d;
    d << fmtTime(h->median_ns) << " median (micro-benchmark: no residuals)";
    verdict(h->median_ns <= 3000, "hosted measurement, n = 14, <= 3 us", d.str());
  }
  for (const char* name : {"sim/pd/ideal/cpodes/out", "sim/eq22/realistic/rk-merson/out"})
    if (const Result* r = get(name)) {
      const double share = r->counters.at("out_share");
      std::ostringstream d;
      d << std::setprecision(3) << "out_share " << share << " (max " << r->counters.at("out_share_max")
        << ", commit " << r->counters.at("commit_share") << "), wall with / without output "
        << r->counters.at("wall_ratio") << " (" << name << ")" << residuals(*r);
      verdict(share <= 0.10, "trajectory writing <= 10 % of a run", d.str());
    }
}

/// Checks that the allocation counter sees an Eigen (malloc) and an operator new
/// allocation, so that a count of 0 means something.
bool allocCounterWorks() {
  long eigen = 0, cxx = 0;
  {
    testing::alloc_count::Scope s;
    Eigen::VectorXd v(64);
    benchmark::DoNotOptimize(v.data());
    eigen = s.allocations();
  }
  {
    testing::alloc_count::Scope s;
    auto* p = new std::vector<int>(16);
    benchmark::DoNotOptimize(p->data());
    delete p;
    cxx = s.allocations();
  }
  return eigen > 0 && cxx > 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The work-precision study (benchmarks/work_precision.cpp) is not a Google Benchmark run.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--work-precision") return bench::workPrecisionMain(argc, argv);
  if (!allocCounterWorks()) {
    std::cerr << "walker-bench: the allocation counter does not see malloc / operator new\n";
    return 1;
  }
  benchmark::AddCustomContext("cpu_model", bench::cpuModel());
  benchmark::AddCustomContext("simbody", "Debian libsimbody3.7 (3.7+dfsg)");
  benchmark::AddCustomContext("malloc_interposed", testing::alloc_count::mallocInterposed() ? "yes" : "no");
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Collector collector(benchmark::CreateDefaultDisplayReporter());
  benchmark::RunSpecifiedBenchmarks(&collector);
  summary(collector, collector.machineReadable() ? std::cerr : std::cout);
  benchmark::Shutdown();
  return 0;
}
