// walker: the command-line front end over the model, controller and verification
// libraries.  Thin: parse arguments, call the libraries, print.
//
//   walker simulate   [--morphology P] [--law ID] [--duration T] [--out run.csv] ...
//   walker morphology show|write|validate|export-urdf ...
//   walker model import-urdf ROBOT.urdf --feet LINK,... [--foot-radius R] --out ROBOT.json
//   walker laws
//   walker plot run.csv --out DIR       walker animate run.csv --out run.html
//   walker verify ...                   walker --version
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include <walker/apps/animate.hpp>
#include <walker/apps/plot.hpp>
#include <walker/apps/plugins.hpp>
#include <walker/apps/progress.hpp>
#include <walker/apps/stability.hpp>
#include <walker/controller/gait.hpp>
#include <walker/controller/law_table.hpp>
#include <walker/controller/laws.hpp>
#include <walker/core/constants.hpp>
#include <walker/core/split_mix64.hpp>
#include <walker/io/files.hpp>
#include <walker/model/gait_geometry.hpp>
#include <walker/model/morphology.hpp>
#include <walker/model/simbody/walker_model.hpp>
#include <walker/model/urdf.hpp>
#include <walker/model/urdf_import.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/report/report.hpp>
#include <walker/verification/report/run_analysis.hpp>
#include <walker/verification/runner/falsify.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/simulation/controller_file.hpp>
#include <walker/verification/simulation/equilibrium.hpp>
#include <walker/verification/simulation/run_limits.hpp>
#include <walker/verification/simulation/run_reference.hpp>
#include <walker/verification/simulation/run_spec.hpp>
#include <walker/verification/simulation/simulation.hpp>

namespace {

using namespace walker;

struct SimulateArgs {
  std::string morphology = "arachnid";
  std::string law = "pd";
  /// Tier, mode, rate, PSS, GAF, sensors, integrator, accuracy, duration, output interval
  /// and torque limits, as the options set them; the law, gains and reference are filled
  /// from the rest by runSimulate.
  verify::RunSpec run;
  std::string out;
  unsigned long long seed = 0;
  double perturb = 0;
  double drop = 0;
  verify::Start start = verify::Start::standing;
  std::string controller;
  verify::ReferenceSpec reference;  // the gait, its parameters, the reconfiguration's blend
  std::string reconfigure;          // FROM:TO@Ts (model::parseReconfiguration)
  std::string plot_dir;
  std::string animate;          // --animate FILE: the run's HTML animation
  bool quiet = false;           // no progress line
  bool fast = false;            // --fast: the preset below was applied
  SimulateArgs() { run.max_wall_seconds = 3600; }  // --max-wall's default: an hour
};

/// `--fast`: the cheapest integrator and setting that keep the trunk within 1e-3 m of the
/// finest run over 1 s of pd and eq22 stance sampled at 1 kHz (benchmarks/README.md,
/// "Work-precision"), for gait and gain iteration.  Its energy checks report and do not
/// gate (fixed steps, or an accuracy above the gating range).
struct FastPreset {
  sim::IntegratorKind integrator;
  double accuracy;
  int substeps;
  double rate_hz;
};
constexpr FastPreset kFast{sim::IntegratorKind::rk_merson, 1e-2, 4, 1000};

std::string fastText() {
  std::ostringstream os;
  os << "sampled at " << kFast.rate_hz << " Hz, " << sim::toString(kFast.integrator);
  if (kFast.integrator == sim::IntegratorKind::rk_merson_fixed)
    os << " with " << kFast.substeps << " steps per sample";
  else
    os << " at accuracy " << std::scientific << std::setprecision(0) << kFast.accuracy;
  return os.str();
}

// The start: standing (perturbed reproducibly: joint angles by ±perturb rad, joint rates
// by ±10·perturb rad/s; lifted by `drop` metres), or the law's equilibrium (its joints
// offset by ±perturb rad with the base re-seated on its feet, the same rates).
void perturbStart(sim::Simulation& sim, const SimulateArgs& a, const model::Morphology& morph,
                  const verify::RunSpec& spec) {
  if (a.start == verify::Start::equilibrium) {
    if (a.drop > 0) throw std::invalid_argument("--drop with --start equilibrium: choose one");
    verify::SplitMix64 rng(a.seed);
    std::vector<double> offsets(sim.model().jointCount(), 0.0);
    if (a.perturb > 0)
      for (double& d : offsets) d = a.perturb * rng.uniform(-1, 1);
    SimTK::State& s = sim.initialState();
    const verify::EquilibriumResult r = verify::equilibriumStart(morph, spec, offsets, s);
    std::printf("  start: the law's equilibrium%s: residual %.2e, %d of %d feet loaded (least "
                "%.3g N)%s\n",
                a.perturb > 0 ? " (joints offset, base re-seated)" : "", r.residual,
                r.feet_loaded, sim.model().footCount(), r.min_foot_load,
                r.converged ? "" : (" NOT CONVERGED: " + r.message).c_str());
    if (!r.converged)
      throw std::runtime_error("--start equilibrium: the equilibrium solve failed: " + r.message);
    if (a.perturb > 0)
      for (const auto& j : sim.model().joints()) s.updU()[j.u] = 10 * a.perturb * rng.uniform(-1, 1);
    return;
  }
  if (a.start == verify::Start::touching) {
    SimTK::State& s = sim.initialState();
    sim.model().setPose(s, sim.model().posture(), 0, 0, 0, a.drop, 0);
  }
  if (a.perturb == 0 && a.drop == 0) return;
  verify::SplitMix64 rng(a.seed);
  std::vector<double> q = sim.model().posture();
  const auto& joints = sim.model().joints();
  for (size_t k = 0; k < q.size(); ++k)
    q[k] = std::clamp(q[k] + a.perturb * rng.uniform(-1, 1), joints[k].lower, joints[k].upper);
  SimTK::State& s = sim.initialState();
  const bool pressed = a.drop == 0 && a.start == verify::Start::standing;
  sim.model().setPose(s, q, 0, 0, 0, a.drop, pressed ? sim.model().staticPenetration() : 0);
  for (const auto& j : joints) s.updU()[j.u] = 10 * a.perturb * rng.uniform(-1, 1);
}

/// CLI11's check of an enum option: its names (core/enum_names.hpp), listed by --help
/// as {a,b,c}; a value outside them is refused with the option, the value and the names
/// ("--mode: mode 'x': expected continuous or sampled").
template <typename E>
CLI::Validator enumNamesCheck() {
  std::string desc;
  for (const std::string& n : enumNameList<E>()) desc += (desc.empty() ? "{" : ",") + n;
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          enumParse<E>(s);
          return {};
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
      },
      desc + "}");
}

/// An option whose value is one of an enum's names, parsed into `target` once.
template <typename E>
CLI::Option* addEnumOption(CLI::App* app, const std::string& name, E& target,
                           const std::string& help) {
  return app
      ->add_option_function<std::string>(
          name, [&target](const std::string& s) { target = enumParse<E>(s); }, help)
      ->check(enumNamesCheck<E>())
      ->default_str(enumToString(target));
}

/// The same for an option without a default (empty until given).
template <typename E>
CLI::Option* addEnumOption(CLI::App* app, const std::string& name, std::optional<E>& target,
                           const std::string& help) {
  return app
      ->add_option_function<std::string>(
          name, [&target](const std::string& s) { target = enumParse<E>(s); }, help)
      ->check(enumNamesCheck<E>());
}

/// Refuses an option value outside [lo, hi] (or (lo, hi] when !lo_inclusive), in the
/// CLI's style: "--rate 1e+12: expected a number in [1, 1e+06] (Hz)".
void checkRange(const char* option, double x, double lo, double hi, bool lo_inclusive,
                const std::string& note) {
  if (std::isfinite(x) && (lo_inclusive ? x >= lo : x > lo) && x <= hi) return;
  std::ostringstream os;
  os << option << " " << x << ": expected a number in " << (lo_inclusive ? "[" : "(") << lo << ", "
     << hi << "]" << (note.empty() ? "" : " (" + note + ")");
  throw std::invalid_argument(os.str());
}

/// The simulate options that bound how long a run takes and what its checks mean
/// (verification/simulation/run_limits.hpp), checked before anything is loaded or run.
void checkSimulateArgs(const SimulateArgs& a, bool sampled) {
  namespace L = verify::limits;
  checkRange("--duration", a.run.duration, L::kMinDuration, L::kMaxDuration, true, "s");
  checkRange("--output-interval", a.run.output_interval, 0, L::kMaxDuration, false, "s");
  if (a.run.duration / a.run.output_interval > L::kMaxOutputSamples)
    throw std::invalid_argument("--output-interval " + std::to_string(a.run.output_interval) +
                                ": expected at least --duration / 1e7 (at most 1e7 output "
                                "samples; they are kept in memory for the checks)");
  checkRange("--accuracy", a.run.accuracy, L::kMinAccuracy, L::kMaxExploratoryAccuracy, true,
             "the tolerance of the printed checks is 10 x accuracy x 1 J; above 1e-4 they "
             "report and do not gate");
  if (sampled) checkRange("--rate", a.run.rate_hz, L::kMinRateHz, L::kMaxRateHz, true, "Hz");
  checkRange("--max-wall", a.run.max_wall_seconds, 0, L::kMaxWallSeconds, false, "s, a week");
  checkRange("--perturb", a.perturb, 0, 1, true, "rad");
  checkRange("--drop", a.drop, 0, 1, true, "m");
  if (!a.plot_dir.empty() && a.out.empty())
    throw std::invalid_argument("--plot needs --out (the plots are drawn from the CSV)");
}

// The right legs of a general robot for the figures (`walker plot`): the feet whose centres
// lie right of the floating base (y < 0 in its frame, standing), rear to front, each with
// the three joints nearest it.  Empty for the walker (the plot knows its legs).
std::vector<apps::PlotLeg> plotLegs(const model::Morphology& m) {
  std::vector<apps::PlotLeg> legs;
  if (!m.isRobot()) return legs;
  const model::Robot& r = m.robot();
  const auto X = model::bodyPoses(r, m.posture);
  std::vector<std::pair<double, apps::PlotLeg>> right;
  for (std::size_t i = 0; i < r.feet.size(); ++i) {
    const model::RobotFoot& f = r.feet[i];
    const Eigen::Vector3d p = X[f.body] * Eigen::Vector3d(f.centre[0], f.centre[1], f.centre[2]);
    const std::vector<int> chain = model::footChain(r, static_cast<int>(i));
    if (p.y() >= 0) continue;
    if (chain.size() < 3)
      throw std::invalid_argument("plot: foot " + f.name + " has " + std::to_string(chain.size()) +
                                  " joints to the floating base; the figures show three per leg");
    apps::PlotLeg leg{f.name, {}};
    for (int j = 0; j < 3; ++j) leg.joints[j] = r.joint(chain[chain.size() - 3 + j]).spec.name;
    right.emplace_back(p.x(), leg);
  }
  if (right.empty())
    throw std::invalid_argument("plot: " + m.name +
                                " has no foot right of its floating base (y < 0)");
  std::stable_sort(right.begin(), right.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [x, leg] : right) legs.push_back(std::move(leg));
  return legs;
}

// Every output of simulate (the CSV, its morphology file beside it, the animation) must be
// neither one of its inputs (the morphology or controller files) nor another output.
void refuseSimulateOverwrites(const SimulateArgs& a, const verify::ReferenceSpec& ref) {
  if (a.out.empty()) return;
  std::vector<std::filesystem::path> inputs = {a.controller};
  if (!ref.reconfigure) inputs.emplace_back(a.morphology);
  std::vector<std::filesystem::path> outputs = {a.out, apps::morphologyPathFor(a.out)};
  if (!a.animate.empty()) outputs.emplace_back(a.animate);
  for (const auto& o : outputs) io::refuseOverwritingInputs(o, inputs, "simulate");
  if (!a.animate.empty()) {
    const auto same = [](const std::filesystem::path& x, const std::filesystem::path& y) {
      std::error_code ec;
      return std::filesystem::weakly_canonical(x, ec) == std::filesystem::weakly_canonical(y, ec);
    };
    if (same(a.animate, a.out) || same(a.animate, apps::morphologyPathFor(a.out)))
      throw std::invalid_argument("simulate: --animate " + a.animate +
                                  " is also the CSV or its morphology file; give another file");
  }
}

/// "; K_D x 0.46 for the 1000 Hz loop" when the default gains were fitted to a sampled loop.
std::string kdScaleText(const verify::ControllerFile& cf, const verify::RunSpec& spec) {
  if (cf.kd_scale == 1) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, "; K_D x %.2g for the %g Hz loop, docs/theory.md section 4.4",
                cf.kd_scale, spec.rate_hz);
  return buf;
}

int runSimulate(const SimulateArgs& a) {
  checkSimulateArgs(a, verify::effectiveMode(a.run) == host::Mode::sampled);
  verify::ReferenceSpec ref = a.reference;
  if (!a.reconfigure.empty()) ref.reconfigure = model::parseReconfiguration(a.reconfigure);
  const model::Morphology morph =
      model::loadMorphology(ref.reconfigure ? ref.reconfigure->from : a.morphology);
  verify::RunSpec spec = a.run;
  spec.reference = verify::runReference(morph, ref);
  spec.law = control::parseLawId(a.law);
  // The controller file's gains, else the robot's, fitted to its control loop
  // (verify::defaultController).
  const verify::ControllerFile cf = a.controller.empty()
                                        ? verify::defaultController(morph, verify::controlPeriod(spec))
                                        : verify::loadControllerFile(a.controller, morph.jointCount());
  spec.gains = cf.gains;
  spec.law36 = cf.law36;
  const control::GafSource gaf = spec.gaf;
  const verify::RunSetup setup = verify::runSetup(spec, morph.jointCount());
  const host::HostOptions& ho = setup.host;
  const sim::SimOptions& so = setup.sim;
  // The figures and the animation are drawn from the CSV: refuse before simulating.
  if (a.out.empty() && !a.plot_dir.empty())
    throw std::invalid_argument("--plot needs --out (the plots are drawn from the CSV)");
  if (a.out.empty() && !a.animate.empty())
    throw std::invalid_argument("--animate needs --out (the animation is made from the CSV)");
  refuseSimulateOverwrites(a, ref);
  sim::Simulation simulation(morph, ho, so, setup.mechanics);
  perturbStart(simulation, a, morph, spec);

  // Every input is read: the CSV goes to a temporary file beside --out, renamed into
  // place at the end (io::AtomicFile); a failed write stops the writing, not the run, and
  // is an error once the run is done.
  std::unique_ptr<io::AtomicFile> csv_file, morph_file;
  std::unique_ptr<sim::CsvWriter> csv;
  if (!a.out.empty()) {
    csv_file = std::make_unique<io::AtomicFile>(a.out);
    morph_file = std::make_unique<io::AtomicFile>(apps::morphologyPathFor(a.out));
    csv = std::make_unique<sim::CsvWriter>(csv_file->stream(), simulation.model());
  }
  std::vector<sim::Sample> samples;
  apps::Progress progress("simulate", a.run.duration, " s simulated",
                          isatty(fileno(stderr)) != 0);
  const sim::RunResult r = simulation.run([&](const sim::Sample& s) {
    if (csv && csv_file->good()) {
      csv->write(s);
      csv_file->good();  // notes the reason of a failed write at once
    }
    samples.push_back(s);
    if (!a.quiet) progress.update(s.t);
  });
  progress.finish();
  const sim::Sample& last = samples.back();
  std::optional<verify::WalkingOptions> walking;
  if (ref.gait == verify::Gait::crawl)
    walking = verify::WalkingOptions{model::gaitGeometry(morph), ref.gait_params};
  const verify::RunAnalysis an = verify::analyseRun(samples, a.run.duration, r.t_end, walking);

  const double mg = simulation.model().totalMass() * model::kGravity;
  std::cout << std::fixed << std::setprecision(4);
  std::cout << "walker simulate: " << morph.name << ", law " << a.law << ", "
            << host::toString(ho.mode)
            << (ho.mode == host::Mode::sampled ? " at " + std::to_string(int(ho.rate_hz)) + " Hz"
                                               : "")
            << ", " << verify::toString(spec.tier) << " tier"
            << ", integrator " << sim::toString(so.integrator);
  if (so.integrator == sim::IntegratorKind::rk_merson_fixed)
    std::cout << ", " << so.substeps << " steps per sample (h = " << std::setprecision(3)
              << 1e3 / (ho.rate_hz * so.substeps) << " ms), tolerances from step doubling\n";
  else
    std::cout << ", accuracy " << std::scientific << std::setprecision(1) << a.run.accuracy
              << std::fixed << std::setprecision(4) << "\n";
  if (a.fast)
    std::cout << "  preset --fast: " << fastText()
              << " (the cheapest to 1e-3 m of trunk position over 1 s of pd and eq22 stance, "
                 "benchmarks/README.md); its energy checks report and do not gate\n";
  std::cout << "  gains: " << verify::gainsText(cf.gains, cf.law36)
            << (a.controller.empty() ? (morph.isRobot() ? " (the robot's, from its weight and legs"
                                                          + kdScaleText(cf, spec) + ")"
                                                        : " (the walker's defaults)")
                                     : " (" + a.controller + ")")
            << "\n";
  std::cout << std::fixed << std::setprecision(4);
  std::cout << "  simulated " << r.t_end << " s in " << r.wall_seconds << " s wall ("
            << std::setprecision(2) << r.realTimeFactor() << "x real time, " << r.steps
            << " steps)" << std::setprecision(4) << "\n";
  if (!r.finished) std::cout << "  STOPPED: " << r.stop_reason << "\n";
  std::cout << "  trunk height: start " << an.z_start << " m, end " << an.z_end
            << " m (second half range " << an.z_range_late * 1000 << " mm)\n";
  std::cout << "  trunk roll/pitch at end: " << an.roll_end * 180 / kPi << " / "
            << an.pitch_end * 180 / kPi << " deg\n";
  std::cout << "  vertical foot forces at end [N]:";
  const auto& feet = simulation.model().feet();
  for (size_t i = 0; i < feet.size(); ++i)
    std::cout << " " << feet[i].name << "=" << an.foot_fz_end[i];
  std::cout << "\n  total " << an.fz_end << " N vs m g = " << mg << " N ("
            << std::setprecision(2) << 100 * (an.fz_end - mg) / mg << "%), feet in contact "
            << an.feet_in_contact_end << "/" << feet.size() << std::setprecision(4) << "\n";
  // The suite's checks (verification/checks/checks.hpp): physics always, the law's own closure.
  verify::CheckOptions co;
  co.accuracy = a.run.accuracy;
  co.law = simulation.host().options().law;
  co.mode = ho.mode;
  co.torque_limits = ho.torque_limits;
  co.robot_energy = simulation.model().gravityPotential(simulation.model().standingState());
  co.plausibility = sim::plausibilityLimits(simulation.host(), simulation.model().standingState(),
                                            sim::bodyNames(morph));
  verify::TrialChecks checks =
      samples.size() >= 2
          ? verify::runChecks(control::lawInfo(ho.law.id), samples, co, false, false)
          : verify::TrialChecks{};
  // An exploratory accuracy (looser than the suites' 1e-4): the energy checks are printed
  // against 10 x accuracy x 1 J but do not gate, as under fixed steps.
  const bool loose = a.run.accuracy > verify::limits::kMaxAccuracy &&
                     so.integrator != sim::IntegratorKind::rk_merson_fixed;
  if (loose) verify::ungateEnergyChecks(checks);
  std::cout << std::scientific << std::setprecision(2);
  // Fixed steps: the tolerance is the run's step-doubling estimate, which is not a bound,
  // so the verdict is "within" or "beyond" it and does not set the exit status.
  auto verdict = [loose](const verify::CheckResult& r) -> std::string {
    if (r.gating) return r.pass ? "ok" : "EXCEEDED";
    if (loose)
      return std::string(r.pass ? "within" : "BEYOND") +
             " the tolerance (not gated: accuracy above the gating range 1e-4; rerun with "
             "--accuracy 1e-6 to check)";
    return r.pass ? "within the estimate (not gated: fixed steps)"
                  : "BEYOND the estimate (not gated: fixed steps; rerun with rk-merson to check)";
  };
  const char* tol_name =
      so.integrator == sim::IntegratorKind::rk_merson_fixed ? "step-doubling estimate" : "tolerance";
  std::cout << "  energy balance KE + PE_g - W_act - W_c - W_stop - W_body: worst drift " << checks.physics.worst
            << " J, " << tol_name << " " << checks.physics.tol << " J there (margin "
            << std::setprecision(3) << std::fixed << checks.physics.margin << ") "
            << verdict(checks.physics) << "\n";
  if (checks.closure.ran)
    std::cout << std::scientific << std::setprecision(2) << "  closure of the law's balance: worst "
              << checks.closure.worst << " J, " << tol_name << " " << checks.closure.tol
              << " J (margin " << std::fixed << std::setprecision(3) << checks.closure.margin
              << ") " << verdict(checks.closure) << "; Pi = " << std::scientific
              << std::setprecision(3) << last.ledger.Pi << " J, W_rot = " << last.ledger.W_rot
              << " J\n";
  if (a.fast)
    std::cout << std::setprecision(3) << std::defaultfloat << "  --fast: " << r.realTimeFactor()
              << "x real time at an energy residual of " << std::scientific << std::setprecision(2)
              << checks.physics.worst << " J (KE + PE_g - W_act - W_c - W_stop - W_body)\n";
  std::cout << std::fixed << std::setprecision(3)
            << "  plausible (nothing through the floor, no joint past its limit by more than "
            << co.plausibility.limit_tolerance << ", no collapse, no foot sliding more than "
            << co.plausibility.slide << " m in stance): "
            << (checks.plausible.pass ? "yes" : "NO: " + checks.plausible.detail) << "\n";
  std::cout << std::scientific << std::setprecision(2);
  std::cout << "  contact subsystem bookkeeping W_c + W_body + dPE_contact + E_dissipated: "
            << an.contact_books << " J (not gated: docs/theory.md section 5, check 1)\n";
  if (an.walking) {
    const verify::WalkingAnalysis& w = *an.walking;
    std::cout << std::fixed << std::setprecision(3) << "  tracking RMS error per leg [rad]:";
    for (size_t leg = 0; leg < feet.size(); ++leg)
      std::cout << " " << feet[leg].name << "=" << w.tracking_rms[leg];
    const std::string peak_joint =
        w.peak_joint >= 0 ? simulation.model().joints()[w.peak_joint].name : "";
    std::cout << "\n  peak |tau| " << w.peak_tau << " N m (" << peak_joint << "), peak |tau_pss| "
              << w.peak_tau_pss << " N m; max |roll|,|pitch| " << w.max_tilt * 180 / kPi
              << " deg; lowest trunk " << w.lowest_trunk / an.z_start * 100 << "% of start\n";
    std::cout << "  stance phases per foot, touchdowns per phase / fraction of the phase loaded "
                 "(phases):";
    for (const verify::FootStance& f : w.stance) {
      std::cout << " " << f.leg << "=";
      if (f.phases == 0)
        std::cout << "-";
      else
        std::cout << std::setprecision(2) << f.touchdowns_per_phase << "/" << std::setprecision(3)
                  << f.loaded_fraction << " (" << f.phases << ")";
    }
    std::cout << std::fixed << std::setprecision(3) << "\n  walked " << w.dx << " m along x ("
              << w.dy << " m along y) in " << r.t_end << " s: " << w.speed << " m/s\n";
  }
  if (csv) {
    csv_file->commit();  // throws io::WriteError naming the file
    // The body shapes of the run, for `walker animate` (apps/animate.hpp).
    morph_file->stream() << model::toJson(morph) << "\n";
    morph_file->commit();
    std::cout << "  wrote " << a.out << " and " << apps::morphologyPathFor(a.out) << "\n";
  }
  // The exit status says whether the run finished and its own checks held.
  const bool checks_held = (checks.physics.pass || !checks.physics.gating) &&
                           (!checks.closure.ran || checks.closure.pass || !checks.closure.gating);
  const bool plausible = !checks.plausible.ran || checks.plausible.pass;
  if (!plausible)
    std::cout << "  FAILED: the run is not physically plausible (exit status 1): "
              << checks.plausible.detail << "\n";
  if (!checks_held)
    std::cout << "  FAILED: "
              << (!checks.physics.pass && checks.closure.ran && !checks.closure.pass
                      ? "the energy balance and the closure"
                  : !checks.physics.pass ? "the energy balance"
                                         : "the closure of the law's balance")
              << " EXCEEDED the tolerance (exit status 1): "
              << (!checks.physics.pass ? checks.physics.detail : checks.closure.detail) << "\n";
  if (!checks_held)
    for (const auto& [name, c] : {std::pair{"physics", &checks.physics}, {"closure", &checks.closure}})
      if (c->ran && c->gating && !c->pass)
        if (const std::string hint = report::accuracyHint(name, c->worst, c->tol, a.run.accuracy, "simulate");
            !hint.empty())
          std::cout << "  hint: " << hint << "\n";
  if (!a.plot_dir.empty()) {
    apps::PlotOptions po;
    po.right_legs = plotLegs(morph);
    po.pss_budget = a.run.pss_budget;
    po.kp_nominal = ho.law.gains.K_P.size() ? ho.law.gains.K_P[0] : 0;
    po.seen_label = !ho.sensing                         ? "seen by the law: exact"
                    : gaf == control::GafSource::pads    ? "pressure pads"
                    : gaf == control::GafSource::encoder ? "encoder estimate"
                                                         : "seen by the law: exact";
    const int status = apps::plotRun(a.out, a.plot_dir, std::cout, po);
    if (status != 0) return status;
  }
  if (!a.animate.empty()) {
    const int status = apps::animateRun(a.out, a.animate, std::cout);
    if (status != 0) return status;
  }
  return r.finished && checks_held && plausible ? 0 : 1;
}

/// Parses a whole number: digits only, no sign, no suffix, at most max.
std::optional<long> wholeNumber(const std::string& s, long max) {
  if (s.empty() || s.size() > 18 || s.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const long v = std::stol(s);
  if (v > max) return std::nullopt;
  return v;
}

/// A seed: a whole number in [0, 2^64 - 1], digits only (CLI11 would wrap "-5" around).
std::uint64_t parseSeed(const char* option, const std::string& s) {
  std::uint64_t v = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || ptr != end)
    throw std::invalid_argument(std::string(option) + " '" + s +
                                "': expected a whole number in [0, 18446744073709551615]");
  return v;
}

/// --shard i/K: two whole numbers, 0 <= i < K.
void parseShard(const std::string& s, verify::VerifyOptions& vo) {
  const auto slash = s.find('/');
  const std::optional<long> i =
      slash == std::string::npos ? std::nullopt : wholeNumber(s.substr(0, slash), 1000000);
  const std::optional<long> k =
      slash == std::string::npos ? std::nullopt : wholeNumber(s.substr(slash + 1), 1000000);
  if (!i || !k || *k < 1 || *i >= *k)
    throw std::invalid_argument(
        "--shard '" + s + "': expected i/K with whole numbers 0 <= i < K <= 1000000, e.g. 0/4");
  vo.shard = static_cast<int>(*i);
  vo.shards = static_cast<int>(*k);
}

void printMorphology(const model::Morphology& m, bool as_json) {
  if (as_json) {
    std::cout << model::toJson(m) << "\n";
    return;
  }
  std::cout << "morphology " << m.name << (m.isRobot() ? " (robot)" : "") << ": "
            << m.footCount() << (m.isRobot() ? " feet, " : " legs, ") << m.jointCount()
            << " joints, total mass " << m.totalMass() << " kg\n";
  std::cout << "  " << m.description << "\n  bodies:\n";
  if (m.isRobot()) {
    const model::Robot& r = m.robot();
    for (const auto& b : r.bodies)
      std::cout << "    " << b.name << "  mass " << b.inertial.mass << " kg"
                << (b.parent < 0 ? ", the floating base"
                                 : ", on " + b.joint.spec.name + " (" +
                                       model::toString(b.joint.type) + ") to " +
                                       r.bodies[b.parent].name)
                << "\n";
  } else {
    for (const auto& s : m.walker().segments)
      std::cout << "    trunk_" << s.name << "  mass " << s.body.mass << " kg, size "
                << s.size[0] << " x " << s.size[1] << " x " << s.size[2] << " m\n";
    static const char* kLinks[3] = {"coxa", "femur", "tibia"};
    for (const auto& l : m.walker().legs)
      for (int j = 0; j < 3; ++j)
        std::cout << "    " << l.name << "_" << kLinks[j] << "  mass " << l.links[j].body.mass
                  << " kg, length " << l.links[j].length << " m\n";
  }
  std::cout << "  joints (" << (m.isRobot() ? "joint numbering" : "paper order")
            << "): number name [lower, upper] rad, torque limit N m, speed limit rad/s, "
               "posture rad\n";
  const auto joints = m.joints();
  for (size_t k = 0; k < joints.size(); ++k)
    std::cout << "    " << std::setw(2) << k + 1 << " " << std::left << std::setw(16)
              << joints[k]->name << std::right << " [" << joints[k]->lower << ", "
              << joints[k]->upper << "]  " << joints[k]->torque_limit << "  "
              << joints[k]->speed_limit << "  " << m.posture[k] << "\n";
  if (m.isRobot()) {
    std::cout << "  feet:\n";
    for (const auto& f : m.robot().feet)
      std::cout << "    " << f.name << "  radius " << f.radius << " m on "
                << m.robot().bodies[f.body].name << " at (" << f.centre[0] << ", " << f.centre[1]
                << ", " << f.centre[2] << ") m\n";
    std::cout << "  contact:";
  } else {
    std::cout << "  foot radius " << m.walker().foot_radius << " m; contact:";
  }
  std::cout << " stiffness " << m.contact.stiffness << " Pa, dissipation " << m.contact.dissipation
            << " s/m, friction " << m.contact.static_friction << "/"
            << m.contact.dynamic_friction << "/" << m.contact.viscous_friction
            << ", transition velocity " << m.contact.transition_velocity << " m/s\n";
}

// walker model import-urdf: the URDF as a model file, and how it stands.
struct ImportArgs {
  std::string urdf, out, feet, posture;
  model::UrdfImportOptions options;
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> items;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

int runImportUrdf(ImportArgs a) {
  a.options.feet = splitList(a.feet);
  for (const std::string& item : splitList(a.posture)) {
    const auto eq = item.find('=');
    std::size_t used = 0;
    double value = 0;
    try {
      if (eq == std::string::npos) throw std::invalid_argument("no =");
      value = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw std::invalid_argument("--posture '" + item + "': expected JOINT=VALUE, e.g. knee=1.2");
    }
    a.options.posture.emplace_back(item.substr(0, eq), value);
  }
  io::refuseOverwritingInputs(a.out, {a.urdf}, "import-urdf");
  const model::UrdfImport imported = model::importUrdfFile(a.urdf, a.options);
  const model::Morphology& m = imported.model;
  // The standing height: the robot lowered, level, in its posture, until its lowest foot
  // touches (and presses in by the static penetration).
  model::WalkerModel wm(m);
  wm.finalize();
  const SimTK::State s = wm.standingState();
  const std::vector<double> gaps = wm.footClearances(s);
  io::writeFileAtomically(a.out, model::toJson(m) + "\n");
  std::cout << std::setprecision(4) << "walker model import-urdf: " << a.urdf << " -> " << a.out
            << "\n  robot " << m.name << ": " << m.robot().bodies.size() << " bodies, "
            << m.jointCount() << " joints, " << m.footCount() << " feet, total mass "
            << m.totalMass() << " kg\n  " << m.description << "\n  joint numbering:";
  const auto names = m.jointNames();
  for (std::size_t k = 0; k < names.size(); ++k) std::cout << " " << k + 1 << "=" << names[k];
  std::cout << "\n";
  for (const std::string& note : imported.notes) std::cout << "  " << note << "\n";
  std::cout << "  standing: floating base origin at z = "
            << wm.base().getBodyOriginLocation(s)[2] - m.ground.height
            << " m over the ground (posture, level base, lowest foot pressed in by "
            << wm.staticPenetration() * 1000 << " mm); foot clearances [mm]:";
  const double lowest = *std::min_element(gaps.begin(), gaps.end());
  int touching = 0;
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    std::cout << " " << wm.feet()[i].name << "=" << (gaps[i] - lowest) * 1000;
    touching += gaps[i] - lowest < 1e-3;
  }
  std::cout << "\n  " << touching << " of " << gaps.size()
            << " feet within 1 mm of the ground in the standing posture"
            << (touching < static_cast<int>(gaps.size())
                    ? " (the others stand off: change the posture with --posture)"
                    : "")
            << "\n";
  return 0;
}

void printLaws() {
  // Columns sized to their widest entry; the torque on a second line, indented.
  // Every law of the table (controller/laws/list.hpp, then any a plugin registered), with
  // the help text its file gives.
  struct Row {
    std::string id, eq, kind, literal, accounted, torque, help;
  };
  std::vector<Row> rows = {{"id", "eq", "kind", "claim (literal)", "claim (accounted)", "", ""}};
  for (control::LawId id : control::lawIds()) {
    const control::LawEntry& entry = control::lawEntry(id);
    const control::LawInfo& L = entry.info;
    std::string terms = L.terms;
    if (terms == "(none)") terms.clear();
    else if (terms.size() > 1 && (terms[0] == '+' || terms[0] == '-') && terms[1] != ' ')
      terms.insert(1, " ");
    std::string torque = "tau = K_P e - K_D qdot" + (terms.empty() ? "" : " " + terms);
    if (L.has_pss) torque += std::string(" + v sigma, sigma = ") + L.sigma;
    rows.push_back({entry.name, L.equation ? std::to_string(L.equation) : "-", L.kind,
                    L.claim.literal, L.claim.accounted, torque, entry.help});
  }
  std::size_t w[4] = {0, 0, 0, 0};
  for (const Row& r : rows)
    for (const auto& [k, text] : {std::pair<int, const std::string*>{0, &r.id}, {1, &r.eq},
                                  {2, &r.kind}, {3, &r.literal}})
      w[k] = std::max(w[k], text->size());
  for (const Row& r : rows) {
    std::cout << std::left << std::setw(w[0] + 2) << r.id << std::setw(w[1] + 2) << r.eq
              << std::setw(w[2] + 2) << r.kind << std::setw(w[3] + 2) << r.literal << r.accounted
              << std::right << "\n";
    if (!r.torque.empty()) std::cout << std::string(w[0] + 2, ' ') << r.torque << "\n";
    if (!r.help.empty()) std::cout << std::string(w[0] + 2, ' ') << r.help << "\n";
  }
}

/// "pd, eq2, ...": the laws of the table, for the options' help.
std::string lawList() {
  std::string s;
  for (const std::string& name : control::lawNames()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

/// walker simulate --initial ROW: the start walker falsify found, replayed.
int replayRow(const std::string& row_file, const std::string& csv) {
  const verify::Replay r = verify::replayFalsified(row_file, csv);
  std::cout << "replayed " << row_file << ": " << r.row.law << " on " << r.row.family << ", "
            << (r.row.ok ? "finished" : "did not finish: " + r.row.error) << " at t = "
            << r.row.t_end << " s; gating " << (r.row.gating_passed ? "passed" : "failed")
            << "\n  robustness (" << r.claim << "): recorded " << std::setprecision(17)
            << r.recorded << ", replayed " << r.replayed << std::setprecision(6) << " ("
            << (r.reproduced ? "reproduced to the row's digits" : "NOT reproduced") << ")\n";
  if (!csv.empty()) std::cout << "Wrote " << csv << "\n";
  return r.reproduced ? 0 : 1;
}

/// The message and exit status of the exception in flight (call from a catch block): bad
/// input (a refused plugin, report, model file or argument) exits 2, anything else 1.  One
/// place for the commands and the verify worker alike.
int reportError() {
  try {
    throw;
  } catch (const model::MorphologyError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const apps::PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const report::ReportError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  io::installTemporaryCleanup();  // an interrupted command leaves no temporary file behind
  // `walker [--plugin PATH]... verify-worker ARGS`: one job of `walker verify`, run in a
  // process of its own (verify::runWorker; not for use by hand, so not in --help), with the
  // plugins of the `verify` that started it.
  int first = 1;
  std::vector<std::string> worker_plugins;
  while (first + 1 < argc && std::string(argv[first]) == "--plugin") {
    worker_plugins.emplace_back(argv[first + 1]);
    first += 2;
  }
  if (first < argc && std::string(argv[first]) == "verify-worker") {
    try {
      for (const std::string& path : worker_plugins) apps::loadPlugin(path);
      return verify::runWorker(std::vector<std::string>(argv + first + 1, argv + argc));
    } catch (...) {
      return reportError();
    }
  }
  CLI::App app{"Metamorphic Walker: the paper's controllers on a Simbody model, and their "
               "verification"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("walker ") + WALKER_PROJECT_VERSION + " (git " +
                                        WALKER_VERSION + ")");

  std::vector<std::string> plugin_paths;
  app.add_option("--plugin", plugin_paths,
                 "load a shared library of laws (controller/plugin.hpp) before the command; "
                 "repeatable")
      ->type_name("PATH.so");

  SimulateArgs sa;
  auto* sim = app.add_subcommand("simulate", "Simulate the walker under a control law");
  sim->add_option("--morphology", sa.morphology, "preset name (mammal, arachnid) or JSON file")
      ->capture_default_str();
  sim->add_option("--law", sa.law, "control law id: " + lawList())->capture_default_str();
  auto* mode_opt = addEnumOption(sim, "--mode", sa.run.mode, "continuous or sampled");
  addEnumOption(sim, "--start", sa.start,
                "standing (feet pressed in by the static load, at the posture), touching (the "
                "lowest foot just touching), equilibrium (the law's own static equilibrium)");
  addEnumOption(sim, "--mechanics", sa.run.mechanics,
                "the robot (compliant), or a referee's control: fixed-base (base locked, no "
                "ground), rotation-locked (base orientation held, compliant feet), "
                "rigid-feet (each foot's sphere centre held by a constraint, no compliant "
                "contact; the laws that feed contact forces back run sampled only)");
  auto* rate_opt = sim->add_option("--rate", sa.run.rate_hz,
                                   "sampled mode control rate [Hz] (default 4000; 1000 in the "
                                   "realistic tier)");
  addEnumOption(sim, "--tier", sa.run.tier,
                "ideal (exact measurement) or realistic (sampled, torque/speed limits, "
                "encoders, estimated GAF)");
  addEnumOption(sim, "--gaf", sa.run.gaf, "realistic tier's GAF source");
  addEnumOption(sim, "--pss", sa.run.pss, "PSS form");
  sim->add_option("--eps", sa.run.eps, "PSS threshold epsilon [rad/s]")->capture_default_str();
  sim->add_option("--pss-budget", sa.run.pss_budget, "per-joint PSS torque budget [N m], 0 = off")
      ->capture_default_str();
  sim->add_option("--duration", sa.run.duration, "simulated time [s]")->capture_default_str();
  sim->add_option("--output-interval", sa.run.output_interval, "CSV row spacing [s]")
      ->capture_default_str();
  auto* accuracy_opt =
      sim->add_option("--accuracy", sa.run.accuracy,
                      "integrator accuracy (up to 1e-4 the energy checks gate; up to 1e-2 for "
                      "exploratory runs, where they report only)")
          ->capture_default_str();
  auto* integrator_opt = addEnumOption(
      sim, "--integrator", sa.run.integrator,
      "default: cpodes in continuous mode, rk-merson in sampled mode; rk-merson-fixed "
      "(sampled): fixed steps with a step-doubling error estimate");
  auto* substeps_opt = sim->add_option("--substeps", sa.run.substeps,
                                       "rk-merson-fixed: steps per control period (even)")
                           ->capture_default_str();
  sim->add_flag("--fast", sa.fast,
                "preset for gait and gain iteration: " + fastText() +
                    ", the cheapest to 1e-3 m over 1 s of stance (benchmarks/README.md); energy "
                    "checks report, not gate");
  sim->add_option("--out", sa.out, "CSV file of the trajectory (columns: README.md)");
  sim->add_option("--max-wall", sa.run.max_wall_seconds,
                  "wall-time budget [s]: the run stops there, exit status 1")
      ->capture_default_str();
  std::string sim_seed = "0";
  sim->add_option("--seed", sim_seed, "seed of the start perturbation")->capture_default_str();
  sim->add_option("--perturb", sa.perturb, "start perturbation: joint angles +-P rad, rates "
                                           "+-10P rad/s")->capture_default_str();
  sim->add_option("--drop", sa.drop, "start with the lowest foot this high above ground [m]")
      ->capture_default_str();
  sim->add_flag("--torque-limits", sa.run.torque_limits, "clamp torques to the joints' limits");
  sim->add_option("--velocity-cutoff", sa.run.sensors.velocity_cutoff_hz,
                  "realistic tier: cut-off of the encoder rate filter [Hz]")->capture_default_str();
  sim->add_option("--accel-cutoff", sa.run.sensors.accel_cutoff_hz,
                  "realistic tier: cut-off of the CoM acceleration filter [Hz]")
      ->capture_default_str();
  sim->add_option("--encoder-bits", sa.run.sensors.encoder_bits,
                  "realistic tier: encoder bits per turn")
      ->capture_default_str();
  sim->add_option("--stance-band", sa.run.sensors.stance_band,
                  "realistic tier, encoder GAF: feet within this height of the lowest are "
                  "stance feet [m]")->capture_default_str();
  addEnumOption(sim, "--gait", sa.reference.gait,
                "crawl: the crawl gait (one leg in swing at a time); default: hold the posture");
  sim->add_option("--step-length", sa.reference.gait_params.step_length,
                  "crawl stride of a foot [m]")
      ->capture_default_str();
  sim->add_option("--step-height", sa.reference.gait_params.step_height, "crawl foot lift [m]")
      ->capture_default_str();
  sim->add_option("--period", sa.reference.gait_params.period, "crawl cycle period [s]")
      ->capture_default_str();
  sim->add_option("--duty", sa.reference.gait_params.duty_factor, "crawl duty factor")
      ->capture_default_str();
  sim->add_option("--sway", sa.reference.gait_params.sway,
                  "crawl lateral body sway away from the swinging side [m] (wave gait; 0: none)")
      ->capture_default_str();
  sim->add_option("--reconfigure", sa.reconfigure,
                  "FROM:TO@Ts: start as morphology FROM, blend the posture (and gait) into TO's "
                  "from time T, e.g. mammal:arachnid@5s");
  sim->add_option("--reconfigure-duration", sa.reference.blend_duration, "blend duration [s]")
      ->capture_default_str();
  sim->add_option("--plot", sa.plot_dir, "also draw the paper's figures from --out into DIR");
  sim->add_option("--animate", sa.animate, "also write the run's 3-D animation (HTML) to FILE");
  sim->add_flag("--quiet", sa.quiet, "no progress line on stderr");
  std::string sim_initial;
  sim->add_option("--initial", sim_initial,
                  "replay a start written by walker falsify (OUT/worst.json): its suite, law, "
                  "run and State; only --out applies; exit 1 unless the row's robustness is "
                  "reproduced");
  sim->add_option("--controller", sa.controller,
                  "controller JSON file: gains and law (36) parameters (README.md)");

  auto* morph = app.add_subcommand("morphology", "Show, write, validate or export morphologies");
  morph->require_subcommand(1);
  std::string m_src, m_out;
  bool m_json = false;
  auto* show = morph->add_subcommand("show", "Print bodies, joints, limits and total mass");
  show->add_option("morphology", m_src, "preset name or JSON file")->required();
  show->add_flag("--json", m_json, "print the morphology as JSON");
  auto* write = morph->add_subcommand("write", "Write a preset to a file for editing");
  write->add_option("preset", m_src, "preset name")->required();
  write->add_option("file", m_out, "output JSON file")->required();
  auto* validate = morph->add_subcommand("validate", "Validate a morphology file");
  validate->add_option("file", m_src, "JSON file or preset")->required();
  auto* urdf = morph->add_subcommand("export-urdf", "Write the morphology as URDF");
  urdf->add_option("morphology", m_src, "preset name or JSON file")->required();
  urdf->add_option("out", m_out, "output .urdf file")->required();

  auto* model_cmd = app.add_subcommand("model", "Bring your own robot: import a URDF");
  model_cmd->require_subcommand(1);
  ImportArgs ia;
  ia.options.contact = model::preset("arachnid").contact;
  auto* import_urdf = model_cmd->add_subcommand(
      "import-urdf", "Write a model file (for any --morphology) from a URDF robot");
  import_urdf->add_option("urdf", ia.urdf, "the URDF file")->required();
  import_urdf->add_option("--feet", ia.feet, "the foot links, comma-separated, in foot order")
      ->required();
  import_urdf->add_option("--foot-radius", ia.options.foot_radius,
                          "foot sphere radius for a foot link without a collision sphere [m]");
  import_urdf->add_option("--out", ia.out, "the model file to write (JSON)")->required();
  import_urdf->add_option("--name", ia.options.name,
                          "the model's name (default: the URDF robot's)");
  import_urdf->add_option("--posture", ia.posture,
                          "standing joint values JOINT=VALUE,... (default: 0, or the nearer "
                          "limit when 0 is outside a joint's limits)");
  model::Contact& ic = ia.options.contact;
  import_urdf->add_option("--stiffness", ic.stiffness, "effective Hertz modulus E* [Pa]")
      ->capture_default_str();
  import_urdf->add_option("--dissipation", ic.dissipation, "Hunt-Crossley dissipation [s/m]")
      ->capture_default_str();
  import_urdf->add_option("--static-friction", ic.static_friction, "static friction coefficient")
      ->capture_default_str();
  import_urdf->add_option("--dynamic-friction", ic.dynamic_friction, "dynamic friction coefficient")
      ->capture_default_str();
  import_urdf->add_option("--viscous-friction", ic.viscous_friction, "viscous friction [s/m]")
      ->capture_default_str();
  import_urdf->add_option("--transition-velocity", ic.transition_velocity,
                          "Stribeck transition velocity [m/s]")->capture_default_str();
  import_urdf->add_option("--ground-height", ia.options.ground.height, "z of the ground [m]")
      ->capture_default_str();

  auto* laws = app.add_subcommand("laws", "List the control laws with equation, kind and claim");

  apps::StabilityArgs st;
  auto* stab = app.add_subcommand(
      "stability", "The law's equilibrium and the eigenvalues of the linearized closed loop there");
  stab->add_option("--morphology", st.morphology, "preset name or model file")->capture_default_str();
  stab->add_option("--law", st.law, "control law id")->capture_default_str();
  stab->add_option("--controller", st.controller, "controller JSON file (gains)");
  addEnumOption(stab, "--mechanics", st.run.mechanics,
                "compliant, fixed-base or rotation-locked (walker simulate --help)");
  addEnumOption(stab, "--pss", st.run.pss, "PSS form (continuous mode: regularized)");
  stab->add_option("--eps", st.run.eps, "PSS threshold epsilon [rad/s]")->capture_default_str();
  stab->add_option("--modes", st.modes, "eigenvalues to print")->capture_default_str();
  stab->add_option("--observe", st.observe,
                   "simulate this long [s] from the equilibrium displaced along the dominant "
                   "mode and fit its growth rate (the check of the eigenvalue)");
  stab->add_option("--map-kp", st.map_kp, "a map over K_P: LO:HI:N, log-spaced (with --map-kd)");
  stab->add_option("--map-kd", st.map_kd, "and over K_D: LO:HI:N");
  stab->add_option("--out", st.out, "directory for the map (stability_map.csv, .png)");

  verify::FalsifyOptions fo;
  std::string f_seed = "1";
  bool f_no_random = false;
  auto* fals = app.add_subcommand(
      "falsify", "Search a suite family's box of starts for the one that breaks a claim, "
                 "beside random sampling at the same budget (verification/runner/falsify.hpp)");
  fals->add_option("--law", fo.law, "control law id")->required();
  fals->add_option("--claim", fo.claim, "literal or gas")->capture_default_str();
  fals->add_option("--family", fo.family, "the suite family whose box of starts is searched");
  fals->add_option("--experiment", fo.experiment,
                   "an experiment of the suite: its run configuration and its family");
  fals->add_option("--suite", fo.suite, "compiled-in suite (ci, full, realistic) or suite file")
      ->capture_default_str();
  fals->add_option("--budget", fo.budget, "simulations per method")->capture_default_str();
  fals->add_option("--threads", fo.threads,
                   "threads (2 or more: random sampling beside the search)")
      ->capture_default_str();
  fals->add_option("--seed", f_seed, "seed of the search and of random sampling")
      ->capture_default_str();
  fals->add_option("--out", fo.out_dir, "output directory")->capture_default_str();
  fals->add_flag("--no-random", f_no_random, "skip the random-sampling baseline");

  std::string plot_csv, plot_out;
  apps::PlotOptions plot_opts;
  auto* plot =
      app.add_subcommand("plot", "Draw the paper's figures (Figs. 3-11) from a simulate CSV");
  plot->add_option("csv", plot_csv, "CSV written by walker simulate --out")->required();
  plot->add_option("--out", plot_out, "output directory for the PNGs")->required();
  plot->add_option("--pss-budget", plot_opts.pss_budget, "draw the PSS budget in Fig. 9 [N m]");
  plot->add_option("--kp", plot_opts.kp_nominal, "K_P,nom for Fig. 11's effective gain [N m/rad]");
  std::string plot_window;
  plot->add_option("--window", plot_window, "only the time window T0:T1 [s], e.g. 5:7");

  std::string anim_csv, anim_out;
  apps::AnimateOptions anim_opts;
  auto* animate = app.add_subcommand(
      "animate", "Write a self-contained HTML page that plays a simulate CSV in 3-D");
  animate->add_option("csv", anim_csv, "CSV written by walker simulate --out")->required();
  animate->add_option("--out", anim_out, "output HTML file")->required();
  animate->add_option("--morphology", anim_opts.morphology,
                      "the run's morphology (preset or file; default: the .morphology.json "
                      "that simulate wrote beside the CSV)");
  std::string plot_morphology;
  plot->add_option("--morphology", plot_morphology,
                   "the run's model file, for a robot whose legs are not the walker's (which "
                   "joints belong to which right leg)");

  verify::VerifyOptions vo;
  bool v_quiet = false;
  long v_job = -1;
  std::string v_laws, v_shard;
  std::string v_seed;
  auto* ver = app.add_subcommand(
      "verify",
      "Run the verification suite: checks of the paper's claims over seeded random trials");
  auto* suite_opt =
      ver->add_option("--suite", vo.suite, "ci, full, realistic, or a suite JSON file")
          ->capture_default_str();
  std::optional<verify::Tier> v_tier;
  addEnumOption(ver, "--tier", v_tier, "realistic: the realistic robot's suite (sampled, sensors, "
                                    "actuator limits; a rate, GAF and torque-limit sweep; "
                                    "its claims do not gate)");
  ver->add_option("--morphology", vo.morphology,
                  "preset name or model file, e.g. from model import-urdf (default: the suite's)");
  ver->add_option("--laws", v_laws, "comma-separated law ids (default: the suite's)");
  ver->add_option("--controller", vo.controller,
                  "controller JSON file, as simulate takes: the gains and law (36)'s parameters "
                  "of every job (default: the suite's \"controller\", else the robot's)");
  auto* trials_opt =
      ver->add_option("--trials", vo.trials, "trials per family (default: the suite's)");
  auto* seed_opt = ver->add_option("--seed", v_seed, "master seed (default: the suite's)");
  auto* threads_opt =
      ver->add_option("--threads", vo.threads,
                      "jobs at once, each in its own process (default: the number of cores)");
  auto* shard_opt = ver->add_option("--shard", v_shard,
                                    "run only shard i of K, as i/K (jobs k with k mod K == i)");
  ver->add_option("--out", vo.out_dir, "output directory")->capture_default_str();
  bool no_convergence = false;
  ver->add_flag("--no-convergence", no_convergence, "skip the suite's convergence studies");
  auto* job_opt = ver->add_option("--job", v_job,
                                  "rerun job N of the suite alone and write its trajectory "
                                  "(OUT/job-N.csv) and row (OUT/job-N.jsonl)");
  ver->add_flag("--resume", vo.resume,
                "run only the jobs missing from an earlier run in OUT (same options: its "
                "plan.json and rows are checked against this run's plan first)");
  ver->add_flag("--quiet", v_quiet, "no progress lines");
  ver->add_flag("--verbose", vo.verbose, "show the integrators' own messages as they come");
  ver->add_option("--junit", vo.junit, "also write JUnit XML (a test case per trial and check)");
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  auto* merge = ver->add_subcommand("merge", "Combine shard outputs (refuses rows off the plan, duplicates and gaps)");
  merge->add_option("dirs", merge_dirs, "shard output directories")->required();
  merge->add_option("--out", merge_out, "output directory")->required();
  bool merge_any_version = false;
  merge->add_flag("--allow-version-mismatch", merge_any_version,
                  "merge rows of different builds (a warning, and summary.json lists the versions)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const std::string& path : plugin_paths) {
      const apps::LoadedPlugin p = apps::loadPlugin(path);
      std::cerr << "walker: plugin " << p.name << " " << p.version << " (" << p.path
                << "): law" << (p.laws.size() > 1 ? "s" : "");
      for (control::LawId id : p.laws) std::cerr << " " << control::toString(id);
      std::cerr << "\n";
    }
  } catch (const apps::PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  try {
    if (*sim && !sim_initial.empty()) return replayRow(sim_initial, sa.out);
    if (*fals) {
      fo.seed = parseSeed("--seed", f_seed);
      fo.random = !f_no_random;
      return verify::runFalsify(fo, std::cout);
    }
    if (*sim) {
      if (sa.fast) {
        for (const auto& [opt, name] : {std::pair{accuracy_opt, "--accuracy"},
                                        {integrator_opt, "--integrator"},
                                        {substeps_opt, "--substeps"}, {rate_opt, "--rate"}})
          if (opt->count() > 0)
            throw std::invalid_argument(std::string("--fast sets ") + name +
                                        " (its preset: " + fastText() + "): give one or the other");
        if (sa.run.mode != host::Mode::sampled && mode_opt->count() > 0)
          throw std::invalid_argument("--fast with --mode continuous: the preset is " + fastText() +
                                      "; leave out --mode");
        sa.run.mode = host::Mode::sampled;
        sa.run.rate_hz = kFast.rate_hz;
        sa.run.integrator = kFast.integrator;
        sa.run.accuracy = kFast.accuracy;
        sa.run.substeps = kFast.substeps;
      }
      if (sa.run.tier == verify::Tier::realistic && !*rate_opt) sa.run.rate_hz = 1000;
      sa.seed = parseSeed("--seed", sim_seed);
      return runSimulate(sa);
    }
    if (*merge) {
      std::vector<std::filesystem::path> dirs(merge_dirs.begin(), merge_dirs.end());
      report::MergeOptions mo;
      mo.recompute_plan = verify::recomputePlan;
      mo.allow_version_mismatch = merge_any_version;
      const auto r = report::mergeShards(dirs, merge_out, mo);
      for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
      std::cout << "merged " << r.rows << " rows into " << merge_out << "\n";
      return r.summary.value("gating_passed", false) ? 0 : 1;
    }
    if (*ver) {
      if (!v_laws.empty()) {
        std::stringstream ss(v_laws);
        for (std::string id; std::getline(ss, id, ',');) {
          const control::LawId law = control::parseLawId(id);
          if (std::find(vo.laws.begin(), vo.laws.end(), law) != vo.laws.end())
            throw std::invalid_argument("--laws " + v_laws + ": " + id +
                                        " is listed twice (each law's trials would count twice)");
          vo.laws.push_back(law);
        }
      }
      if (*seed_opt) vo.seed = parseSeed("--seed", v_seed);
      if (v_tier == verify::Tier::realistic && !*suite_opt) vo.suite = "realistic";
      vo.convergence = !no_convergence;
      vo.progress = !v_quiet;
      if (*job_opt) vo.job = v_job;
      if (*trials_opt && !(vo.trials >= 0 && vo.trials <= verify::limits::kMaxTrials))
        throw std::invalid_argument("--trials " + std::to_string(vo.trials) +
                                    ": expected an integer in [0, " +
                                    std::to_string(verify::limits::kMaxTrials) + "] (per family)");
      if (*threads_opt && vo.threads < 1)
        throw std::invalid_argument("--threads " + std::to_string(vo.threads) +
                                    ": expected an integer >= 1");
      if (*shard_opt) parseShard(v_shard, vo);
      if (const double jobs = verify::plannedJobCount(verify::effectiveSuite(vo));
          jobs > verify::limits::kMaxJobs) {
        std::ostringstream os;
        os << "the suite with these options plans " << jobs
           << " jobs: expected at most 1e6 (fewer --trials or --laws)";
        throw std::invalid_argument(os.str());
      }
      // Each job in a process of its own (this program, `walker verify-worker`), killed at
      // its wall budget and on interrupt.  Started as /proc/self/exe, the very program that
      // runs, so that a walker rebuilt or reinstalled during a run does not end its jobs
      // ("cannot start: Permission denied" while the linker rewrote it).
      std::error_code ec;
      if (std::filesystem::exists("/proc/self/exe", ec)) {
        vo.worker = {"/proc/self/exe"};
        for (const std::string& path : plugin_paths) vo.worker.insert(vo.worker.end(), {"--plugin", path});
        vo.worker.emplace_back("verify-worker");
      }
      return verify::runVerify(vo, std::cout);
    }
    if (*laws) return printLaws(), 0;
    if (*stab) return apps::runStability(st, std::cout);
    if (*import_urdf) return runImportUrdf(ia);
    if (*plot) {
      if (!plot_window.empty()) plot_opts.window = apps::parseWindow(plot_window);
      if (!plot_morphology.empty())
        plot_opts.right_legs = plotLegs(model::loadMorphology(plot_morphology));
      return apps::plotRun(plot_csv, plot_out, std::cout, plot_opts);
    }
    if (*animate) return apps::animateRun(anim_csv, anim_out, std::cout, anim_opts);
    if (*show) return printMorphology(model::loadMorphology(m_src), m_json), 0;
    if (*write) {
      const std::string json = model::presetJson(m_src);  // before the output is touched
      io::writeFileAtomically(m_out, json);
      std::cout << "wrote preset " << m_src << " to " << m_out << "\n";
      return 0;
    }
    if (*validate) {
      const model::Morphology m = model::loadMorphology(m_src);
      std::cout << m_src << ": valid (" << m.footCount() << (m.isRobot() ? " feet, " : " legs, ")
                << m.jointCount()
                << " joints, " << m.totalMass() << " kg)\n";
      return 0;
    }
    if (*urdf) {
      io::refuseOverwritingInputs(m_out, {m_src}, "export-urdf");
      model::writeUrdf(model::loadMorphology(m_src), m_out);
      std::cout << "wrote " << m_out << "\n";
      return 0;
    }
  } catch (...) {
    return reportError();
  }
  return 0;
}
