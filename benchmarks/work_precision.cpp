// walker-bench --work-precision: for pd and eq22 on 1 s of stance (and eq22 over 0.1 s),
// sampled at 1 kHz and continuous, the wall time of each integrator and setting against
// its trajectory error: the maximum over the output instants of the trunk position's
// distance (and of the largest joint angle difference) from the project's own finest run
// of the same case.  Every run is `walker simulate`'s (verify::runSetup, sim::Simulation,
// the arachnid's default gains, the perturbed stance start of walker-bench's sim/ cases:
// bench::perturbStance, ±0.02 rad, ±0.2 rad/s, seed 1), without the
// torque replay (a check, not the integration).  Timing: every setting of a case once per
// round, rounds repeated (--reps), the median CPU time of the process reported with min and
// max (on a shared machine wall time counts the other jobs), the median wall time beside it.
#include <walker/benchmarks/work_precision.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <string>
#include <vector>

#include <walker/benchmarks/bench_support.hpp>
#include <walker/verification/simulation/controller_file.hpp>
#include <walker/verification/simulation/run_reference.hpp>
#include <walker/verification/simulation/run_spec.hpp>

namespace walker::bench {
namespace {

using Case = WpCase;
using Setting = WpSetting;
using Outcome = WpOutcome;

bool isProject(const Setting& st) { return st.integrator.rfind("mujoco", 0) != 0; }

verify::RunSpec caseSpec(const model::Morphology& morph, const Case& c) {
  verify::RunSpec spec;
  spec.law = c.law;
  spec.mode = c.mode;
  spec.rate_hz = 1000;
  spec.duration = c.duration;
  spec.output_interval = c.interval;
  spec.gains = verify::defaultController(morph).gains;
  spec.reference = verify::runReference(morph, verify::ReferenceSpec{});
  return spec;
}

Outcome runProject(const model::Morphology& morph, const Case& c, const Setting& st, double max_wall) {
  verify::RunSpec spec = caseSpec(morph, c);
  spec.integrator = sim::parseIntegrator(st.integrator);
  spec.accuracy = st.accuracy;
  spec.substeps = st.substeps;
  spec.max_wall_seconds = max_wall;
  verify::RunSetup setup = verify::runSetup(spec, morph.jointCount());
  setup.sim.replay = false;
  if (st.step > 0) setup.sim.fixed_step = st.step;
  sim::Simulation simulation(morph, setup.host, setup.sim, setup.mechanics);
  perturbStance(simulation.model(), simulation.initialState(), c.seed, 0.02, 0.2);
  Outcome o;
  o.physics = 0;
  double e0 = 0;
  const double cpu0 = cpuSeconds();
  const sim::RunResult r = simulation.run([&](const sim::Sample& s) {
    if (o.t.empty()) e0 = s.physicsEnergy();
    o.physics = std::max(o.physics, std::abs(s.physicsEnergy() - e0));
    o.t.push_back(s.t);
    o.p.push_back({s.body_pose[0], s.body_pose[1], s.body_pose[2]});
    o.q.push_back(s.q);
  });
  o.cpu = cpuSeconds() - cpu0;
  o.finished = r.finished;
  o.stop = r.stop_reason;
  o.wall = r.wall_seconds;
  o.steps = r.steps;
  return o;
}

/// Max over the common output instants of |p - p_ref| and max_k |q_k - q_ref,k|.
std::pair<double, double> errors(const Outcome& a, const Outcome& ref) {
  double ep = 0, eq = 0;
  const std::size_t n = std::min(a.t.size(), ref.t.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(a.t[i] - ref.t[i]) > 1e-9)
      throw std::logic_error("work-precision: output instants differ at sample " + std::to_string(i));
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (a.p[i][k] - ref.p[i][k]) * (a.p[i][k] - ref.p[i][k]);
    ep = std::max(ep, std::sqrt(d2));
    for (std::size_t k = 0; k < a.q[i].size(); ++k) eq = std::max(eq, std::abs(a.q[i][k] - ref.q[i][k]));
  }
  return {ep, eq};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

const std::vector<double>& fixedSteps() {
  static const std::vector<double> h = {1e-3, 1e-3 / 2, 1e-3 / 3, 1e-3 / 4, 1e-3 / 5,
                                        1e-3 / 8, 1e-3 / 10, 1e-3 / 20, 1e-3 / 40};
  return h;
}

namespace {

const std::vector<Case>& allCases() {
  using control::LawId;
  static const std::vector<Case> cases = {
      {"pd/sampled-1kHz/1s", LawId::pd, host::Mode::sampled, 1.0, 0.01},
      {"pd/continuous/1s", LawId::pd, host::Mode::continuous, 1.0, 0.01},
      {"eq22/sampled-1kHz/1s", LawId::eq22, host::Mode::sampled, 1.0, 0.01},
      {"eq22/continuous/1s", LawId::eq22, host::Mode::continuous, 1.0, 0.01},
      {"eq22/sampled-1kHz/0.1s", LawId::eq22, host::Mode::sampled, 0.1, 0.01},
  };
  return cases;
}

std::vector<Setting> settingsFor(const Case& c) {
  std::vector<Setting> s;
  for (double a : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}) s.push_back({"rk-merson", a});
  if (c.mode == host::Mode::sampled)
    for (int S : {2, 4, 8, 16}) s.push_back({"rk-merson-fixed", 1e-6, S});
  // The cheaper explicit ones walker simulate also offers: RK3 (error-controlled) and
  // SemiExplicitEuler2 (its fixed 0.25 ms step).
  for (double a : {1e-2, 1e-3, 1e-4}) s.push_back({"rk3", a});
  if (c.mode == host::Mode::sampled) s.push_back({"semi-explicit-euler2", 1e-6, 4, 2.5e-4});
  // First-order Euler at fixed steps that end on the samples, MuJoCo's default's kind.
  if (c.mode == host::Mode::sampled)
    for (double h : fixedSteps()) s.push_back({"semi-explicit-euler", 1e-6, 4, h});
  // CPodes restarts at every sample (benchmarks/README.md): three settings in sampled mode.
  if (c.mode == host::Mode::sampled)
    for (double a : {1e-2, 1e-4, 1e-6}) s.push_back({"cpodes", a});
  else
    for (double a : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}) s.push_back({"cpodes", a});
  return s;
}

/// The finest run of a case: RK-Merson in sampled mode (CPodes restarts at every sample),
/// CPodes in continuous mode (RK-Merson crawls on the PSS laws there).
Setting finest(const Case& c, double accuracy) {
  return {c.mode == host::Mode::sampled ? "rk-merson" : "cpodes", accuracy};
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
  return out;
}

void usage(std::ostream& os) {
  os << "walker-bench --work-precision [--cases C1,C2,...] [--reps N] [--max-wall S]\n"
        "              [--reference-accuracy A] [--seed N] [--data FILE.tsv]\n"
        "cases:";
  for (const Case& c : allCases()) os << " " << c.name;
  os << "\n--reps: timing rounds (default 3; median, min, max); --max-wall: each run's wall\n"
        "budget (default 10 s; a run that hits it is reported as stopped); --reference-accuracy:\n"
        "the finest run's (default 1e-10; the run at 10x it gives the floor of the error);\n"
        "--seed: the start perturbation's seed (default 1; every case, both simulators);\n"
        "--data: the rows as tab-separated values (benchmarks/work_precision_plot.py).\n";
}

double parseNumber(const std::string& opt, const std::string& v, double lo, double hi) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !(x >= lo && x <= hi)) {
    std::ostringstream os;
    os << opt << " '" << v << "': expected a number in [" << lo << ", " << hi << "]";
    throw std::invalid_argument(os.str());
  }
  return x;
}

}  // namespace

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::string WpSetting::label() const {
  std::ostringstream os;
  if (integrator == "rk-merson-fixed")
    os << "S=" << substeps;
  else if (step > 0)
    os << "h=" << std::setprecision(3) << step * 1e3 << "ms";
  else
    os << std::scientific << std::setprecision(0) << accuracy;
  return os.str();
}

WpStart wpStart(const model::Morphology& m, const WpCase& c) {
  model::WalkerModel wm(m);
  wm.finalize();
  SimTK::State s = wm.standingState();
  perturbStance(wm, s, c.seed, 0.02, 0.2);
  wm.system().realize(s, SimTK::Stage::Velocity);
  WpStart out;
  for (const auto& j : wm.joints()) {
    out.q.push_back(s.getQ()[j.q]);
    out.u.push_back(s.getU()[j.u]);
  }
  const SimTK::Transform X = wm.base().getBodyTransform(s);
  const SimTK::Quaternion qt(X.R());
  for (int k = 0; k < 3; ++k) out.p[k] = X.p()[k];
  for (int k = 0; k < 4; ++k) out.quat[k] = qt[k];
  const SimTK::SpatialVec V = wm.base().getBodyVelocity(s);
  for (int k = 0; k < 3; ++k) {
    out.base_u[k] = V[0][k];
    out.base_u[3 + k] = V[1][k];
  }
  return out;
}

control::LawParams wpLawParams(const model::Morphology& m, const WpCase& c) {
  return verify::runSetup(caseSpec(m, c), m.jointCount()).host.law;
}

namespace {

struct Row {
  std::string simulator;
  Setting setting;
  Outcome first;
  std::vector<double> walls, cpus;
  double ep = 0, eq = 0;
  /// The figure of merit: the median CPU time (wall time on a loaded machine counts other
  /// processes' time slices; the wall medians are printed beside it).
  double med() const { return median(cpus); }
};

/// A row of `simulator` at `setting`, before any round has run.
Row rowOf(std::string simulator, const Setting& setting) {
  Row r;
  r.simulator = std::move(simulator);
  r.setting = setting;
  return r;
}

/// The table of one simulator's rows of a case, the cheapest setting to each threshold,
/// and the TSV rows.
std::map<double, const Row*> report(const Case& c, const std::string& simulator,
                                    const std::vector<Row>& rows, std::ofstream& tsv) {
  std::printf("| integrator | setting | CPU [s] median (min-max) | wall [s] median | sim s / CPU s "
              "| steps | trunk error [m] | joint error [rad] | physics residual [J] |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  std::map<double, const Row*> cheapest{{1e-3, nullptr}, {1e-5, nullptr}};
  for (const Row& r : rows) {
    if (r.simulator != simulator) continue;
    const Outcome& o = r.first;
    const double med = r.med();
    const double lo = *std::min_element(r.cpus.begin(), r.cpus.end());
    const double hi = *std::max_element(r.cpus.begin(), r.cpus.end());
    const double wall = median(r.walls);
    const char* name = r.setting.integrator.c_str();
    char phys[32] = "n/a";
    if (o.physics >= 0) std::snprintf(phys, sizeof phys, "%.2e", o.physics);
    if (o.finished) {
      std::printf("| %s | %s | %.3g (%.3g-%.3g) | %.3g | %.3g | %ld | %.2e | %.2e | %s |\n", name,
                  r.setting.label().c_str(), med, lo, hi, wall, c.duration / med, o.steps, r.ep,
                  r.eq, phys);
      for (auto& [th, best] : cheapest)
        if (r.ep <= th && (!best || med < best->med())) best = &r;
    } else {
      std::printf("| %s | %s | stopped at t = %.3g s after %.3g s wall: %s | | | %ld | | | |\n", name,
                  r.setting.label().c_str(), o.t.empty() ? 0.0 : o.t.back(), o.wall, o.stop.c_str(),
                  o.steps);
    }
    if (tsv)
      tsv << simulator << "\t" << c.name << "\t" << name << "\t" << r.setting.label() << "\t" << med
          << "\t" << lo << "\t" << hi << "\t" << wall << "\t" << o.steps << "\t" << r.ep << "\t" << r.eq << "\t"
          << o.physics << "\t" << (o.finished ? 1 : 0) << "\n";
  }
  std::printf("\n");
  for (const auto& [th, best] : cheapest) {
    if (best)
      std::printf("%s, cheapest to %.0e m: %s %s, %.3g s CPU (physics residual %s)\n", simulator.c_str(),
                  th, best->setting.integrator.c_str(), best->setting.label().c_str(), best->med(),
                  best->first.physics >= 0 ? (std::to_string(best->first.physics) + " J").c_str() : "n/a");
    else
      std::printf("%s, cheapest to %.0e m: none of these settings\n", simulator.c_str(), th);
  }
  return cheapest;
}

}  // namespace

int workPrecisionMain(int argc, char** argv, const WpSimulator* extra) {
  std::vector<Case> cases = allCases();
  int reps = 3;
  double max_wall = 10, ref_acc = 1e-10;
  std::uint64_t seed = 1;
  std::string data;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--work-precision") continue;
      if (a == "--help") {
        usage(std::cout);
        return 0;
      }
      if (i + 1 >= argc) throw std::invalid_argument(a + ": expected a value after it (or unknown argument)");
      const std::string v = argv[++i];
      if (a == "--cases") {
        cases.clear();
        for (const std::string& name : split(v)) {
          auto it = std::find_if(allCases().begin(), allCases().end(),
                                 [&](const Case& c) { return c.name == name; });
          if (it == allCases().end()) throw std::invalid_argument("--cases: unknown case '" + name + "'");
          cases.push_back(*it);
        }
      } else if (a == "--reps") {
        reps = static_cast<int>(parseNumber(a, v, 1, 100));
      } else if (a == "--max-wall") {
        max_wall = parseNumber(a, v, 0.1, 3600);
      } else if (a == "--reference-accuracy") {
        ref_acc = parseNumber(a, v, 1e-14, 1e-8);
      } else if (a == "--seed") {
        seed = static_cast<std::uint64_t>(parseNumber(a, v, 0, 1e9));
      } else if (a == "--data") {
        data = v;
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "walker-bench --work-precision: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  }
  const model::Morphology morph = model::loadMorphology("arachnid");
  std::ofstream tsv;
  if (!data.empty()) {
    tsv.open(data);
    if (!tsv) {
      std::cerr << "walker-bench --work-precision: --data " << data << ": cannot write\n";
      return 2;
    }
    tsv << "simulator\tcase\tintegrator\tsetting\tcpu_median_s\tcpu_min_s\tcpu_max_s\twall_median_s\tsteps"
           "\ttrunk_error_m\tjoint_error_rad\tphysics_J\tfinished\n";
  }
  for (Case& c : cases) c.seed = seed;
  std::printf("work-precision: arachnid, default gains, walker-bench's perturbed stance start "
              "(seed %llu), %d rounds, wall budget %.3g s per run, the project's finest run at "
              "accuracy %.0e%s\n",
              static_cast<unsigned long long>(seed), reps, max_wall, ref_acc,
              extra ? (", with " + extra->name).c_str() : "");
  for (const Case& c : cases) {
    std::printf("\n### %s\n\n", c.name.c_str());
    // The finest runs, and the distance of the next finest from them: the floor.
    std::map<std::string, Outcome> refs;
    std::vector<Row> rows;
    auto finestOf = [&](const std::string& simulator, const Setting& fine, const Setting& next,
                        auto run) {
      Outcome ref = run(morph, c, fine, 3600.0);
      const Outcome near = run(morph, c, next, 3600.0);
      if (!ref.finished) {
        std::printf("%s: the finest run stopped: %s\n", simulator.c_str(), ref.stop.c_str());
        return false;
      }
      const auto [fp, fq] = errors(near, ref);
      std::printf("%s finest: %s %s, %.3g s CPU, %ld steps; %s differs from it by %.2e m, "
                  "%.2e rad (the floor of its errors)\n",
                  simulator.c_str(), fine.integrator.c_str(), fine.label().c_str(), ref.cpu,
                  ref.steps, next.label().c_str(), fp, fq);
      refs[simulator] = std::move(ref);
      return true;
    };
    const bool project_ok = finestOf("project", finest(c, ref_acc), finest(c, ref_acc * 10), runProject);
    if (project_ok)
      for (const Setting& st : settingsFor(c)) rows.push_back(rowOf("project", st));
    if (extra && !extra->settings(c).empty() &&
        finestOf(extra->name, extra->finest(c, false), extra->finest(c, true), extra->run))
      for (const Setting& st : extra->settings(c)) rows.push_back(rowOf(extra->name, st));
    std::printf("\n");
    // Rounds: every setting of every simulator once per round (side by side).
    for (int r = 0; r < reps; ++r)
      for (Row& row : rows) {
        if (r > 0 && !row.first.finished) continue;  // out of its budget once: not again
        Outcome o = isProject(row.setting) ? runProject(morph, c, row.setting, max_wall)
                                           : extra->run(morph, c, row.setting, max_wall);
        row.walls.push_back(o.wall);
        row.cpus.push_back(o.cpu);
        if (r == 0) {
          row.first = std::move(o);
          std::tie(row.ep, row.eq) = errors(row.first, refs.at(row.simulator));
        }
      }
    const auto mine = project_ok ? report(c, "project", rows, tsv) : std::map<double, const Row*>{};
    if (extra && refs.count(extra->name)) {
      std::printf("\n");
      const auto theirs = report(c, extra->name, rows, tsv);
      for (const auto& [th, best] : theirs)
        if (best && mine.count(th) && mine.at(th))
          std::printf("to %.0e m: project / %s = %.3g / %.3g s CPU = %.2fx\n", th, extra->name.c_str(),
                      mine.at(th)->med(), best->med(), mine.at(th)->med() / best->med());
    }
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace walker::bench
