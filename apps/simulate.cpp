#include <walker/apps/simulate.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <walker/apps/animate.hpp>
#include <walker/apps/progress.hpp>
#include <walker/core/constants.hpp>
#include <walker/core/split_mix64.hpp>
#include <walker/io/files.hpp>
#include <walker/model/gait_geometry.hpp>
#include <walker/model/simbody/walker_model.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/simulation/controller_file.hpp>
#include <walker/verification/simulation/equilibrium.hpp>
#include <walker/verification/runner/falsify.hpp>
#include <walker/verification/report/report.hpp>
#include <walker/verification/report/run_analysis.hpp>
#include <walker/verification/simulation/run_limits.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/simulation/simulation.hpp>

namespace walker::apps {
namespace {

// The start: standing (perturbed reproducibly, verify::perturbedJoints: joint angles by
// ±perturb rad, joint rates by ±10·perturb rad/s; lifted by `drop` metres), or the law's
// equilibrium (its joints offset by the same draw with the base re-seated on its feet, the
// same rates), as a suite family's draw applies.
void perturbStart(sim::Simulation& sim, const SimulateArgs& a, const model::Morphology& morph,
                  const verify::RunSpec& spec, std::ostream& out) {
  const auto& joints = sim.model().joints();
  if (a.start == verify::Start::equilibrium) {
    if (a.drop > 0) throw std::invalid_argument("--drop with --start equilibrium: choose one");
    verify::SplitMix64 rng(a.seed);
    const verify::InitialState x = verify::perturbedJoints(morph, rng, a.perturb, 10 * a.perturb);
    std::vector<double> offsets(x.q.size(), 0.0);
    for (std::size_t k = 0; k < x.q.size(); ++k) offsets[k] = x.q[k] - morph.posture[k];
    SimTK::State& s = sim.initialState();
    const verify::EquilibriumResult r = verify::equilibriumStart(morph, spec, offsets, s);
    char line[160];
    std::snprintf(line, sizeof line,
                  "  start: the law's equilibrium%s: residual %.2e, %d of %d feet loaded (least "
                  "%.3g N)",
                  a.perturb > 0 ? " (joints offset, base re-seated)" : "", r.residual,
                  r.feet_loaded, sim.model().footCount(), r.min_foot_load);
    out << line << (r.converged ? "" : " NOT CONVERGED: " + r.message) << "\n";
    if (!r.converged)
      throw std::runtime_error("--start equilibrium: the equilibrium solve failed: " + r.message);
    if (a.perturb > 0)
      for (std::size_t k = 0; k < joints.size(); ++k) s.updU()[joints[k].u] = x.qdot[k];
    return;
  }
  if (a.start == verify::Start::touching) {
    SimTK::State& s = sim.initialState();
    sim.model().setPose(s, sim.model().posture(), 0, 0, 0, a.drop, 0);
  }
  if (a.perturb == 0 && a.drop == 0) return;
  verify::SplitMix64 rng(a.seed);
  const verify::InitialState x = verify::perturbedJoints(morph, rng, a.perturb, 10 * a.perturb);
  SimTK::State& s = sim.initialState();
  const bool pressed = a.drop == 0 && a.start == verify::Start::standing;
  sim.model().setPose(s, x.q, 0, 0, 0, a.drop, pressed ? sim.model().staticPenetration() : 0);
  for (std::size_t k = 0; k < joints.size(); ++k) s.updU()[joints[k].u] = x.qdot[k];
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
  checkRange("--fixed-step", a.run.fixed_step, L::kMinFixedStep, L::kMaxFixedStep, true, "s");
  checkRange("--max-wall", a.run.max_wall_seconds, 0, L::kMaxWallSeconds, false, "s, a week");
  checkRange("--perturb", a.perturb, 0, 1, true, "rad");
  checkRange("--drop", a.drop, 0, 1, true, "m");
  if (!a.plot_dir.empty() && a.out.empty())
    throw std::invalid_argument("--plot needs --out (the plots are drawn from the CSV)");
}

// Every output of simulate (the CSV, its morphology file beside it, the animation) must be
// neither one of its inputs (the morphology or controller files) nor another output.
void refuseSimulateOverwrites(const SimulateArgs& a, const verify::ReferenceSpec& ref) {
  if (a.out.empty()) return;
  std::vector<std::filesystem::path> inputs = {a.controller};
  if (!ref.reconfigure) inputs.emplace_back(a.morphology);
  std::vector<std::filesystem::path> outputs = {a.out, morphologyPathFor(a.out)};
  if (!a.animate.empty()) outputs.emplace_back(a.animate);
  for (const auto& o : outputs) io::refuseOverwritingInputs(o, inputs, "simulate");
  if (!a.animate.empty()) {
    const auto same = [](const std::filesystem::path& x, const std::filesystem::path& y) {
      std::error_code ec;
      return std::filesystem::weakly_canonical(x, ec) == std::filesystem::weakly_canonical(y, ec);
    };
    if (same(a.animate, a.out) || same(a.animate, morphologyPathFor(a.out)))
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

}  // namespace

std::vector<PlotLeg> plotLegs(const model::Morphology& m) {
  std::vector<PlotLeg> legs;
  if (!m.isRobot()) return legs;
  const model::Robot& r = m.robot();
  const auto X = model::bodyPoses(r, m.posture);
  std::vector<std::pair<double, PlotLeg>> right;
  for (std::size_t i = 0; i < r.feet.size(); ++i) {
    const model::RobotFoot& f = r.feet[i];
    const Eigen::Vector3d p = X[f.body] * Eigen::Vector3d(f.centre[0], f.centre[1], f.centre[2]);
    const std::vector<int> chain = model::footChain(r, static_cast<int>(i));
    if (p.y() >= 0) continue;
    if (chain.size() < 3)
      throw std::invalid_argument("plot: foot " + f.name + " has " + std::to_string(chain.size()) +
                                  " joints to the floating base; the figures show three per leg");
    PlotLeg leg{f.name, {}};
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

int runSimulate(const SimulateArgs& a, std::ostream& out) {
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
  perturbStart(simulation, a, morph, spec, out);

  // Every input is read: the CSV goes to a temporary file beside --out, renamed into
  // place at the end (io::AtomicFile); a failed write stops the writing, not the run, and
  // is an error once the run is done.
  std::unique_ptr<io::AtomicFile> csv_file, morph_file;
  std::unique_ptr<sim::CsvWriter> csv;
  if (!a.out.empty()) {
    csv_file = std::make_unique<io::AtomicFile>(a.out);
    morph_file = std::make_unique<io::AtomicFile>(morphologyPathFor(a.out));
    csv = std::make_unique<sim::CsvWriter>(csv_file->stream(), simulation.model(),
                                           simulation.host().options().law.id);
  }
  std::vector<sim::Sample> samples;
  Progress progress("simulate", a.run.duration, " s simulated",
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
  out << std::fixed << std::setprecision(4);
  out << "walker simulate: " << morph.name << ", law " << a.law << ", "
            << host::toString(ho.mode)
            << (ho.mode == host::Mode::sampled ? " at " + std::to_string(int(ho.rate_hz)) + " Hz"
                                               : "")
            << ", " << verify::toString(spec.tier) << " tier"
            << ", integrator " << sim::toString(so.integrator);
  if (so.integrator == sim::IntegratorKind::rk_merson_fixed)
    out << ", " << so.substeps << " steps per sample (h = " << std::setprecision(3)
              << 1e3 / (ho.rate_hz * so.substeps) << " ms), tolerances from step doubling\n";
  else if (sim::takesFixedStep(so.integrator))
    out << ", fixed step " << std::setprecision(3) << 1e3 * so.fixed_step
        << " ms (no error control), tolerances from accuracy " << std::scientific
        << std::setprecision(1) << a.run.accuracy << std::fixed << std::setprecision(4) << "\n";
  else
    out << ", accuracy " << std::scientific << std::setprecision(1) << a.run.accuracy
              << std::fixed << std::setprecision(4) << "\n";
  if (a.fast)
    out << "  preset --fast: " << verify::fastText()
              << " (the cheapest to 1e-3 m of trunk position over 1 s of pd and eq22 stance, "
                 "benchmarks/README.md); its energy checks report and do not gate\n";
  out << "  gains: " << verify::gainsText(cf.gains, cf.law36)
            << (a.controller.empty() ? (morph.isRobot() ? " (the robot's, from its weight and legs"
                                                          + kdScaleText(cf, spec) + ")"
                                                        : " (the walker's defaults)")
                                     : " (" + a.controller + ")")
            << "\n";
  out << std::fixed << std::setprecision(4);
  out << "  simulated " << r.t_end << " s in " << r.wall_seconds << " s wall ("
            << std::setprecision(2) << r.realTimeFactor() << "x real time, " << r.steps
            << " steps)" << std::setprecision(4) << "\n";
  if (!r.finished) out << "  STOPPED: " << r.stop_reason << "\n";
  out << "  trunk height: start " << an.z_start << " m, end " << an.z_end
            << " m (second half range " << an.z_range_late * 1000 << " mm)\n";
  out << "  trunk roll/pitch at end: " << an.roll_end * 180 / kPi << " / "
            << an.pitch_end * 180 / kPi << " deg\n";
  out << "  vertical foot forces at end [N]:";
  const auto& feet = simulation.model().feet();
  for (size_t i = 0; i < feet.size(); ++i)
    out << " " << feet[i].name << "=" << an.foot_fz_end[i];
  out << "\n  total " << an.fz_end << " N vs m g = " << mg << " N ("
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
  out << std::scientific << std::setprecision(2);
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
  out << "  energy balance KE + PE_g - W_act - W_c - W_stop - W_body: worst drift " << checks.physics.worst
            << " J, " << tol_name << " " << checks.physics.tol << " J there (margin "
            << std::setprecision(3) << std::fixed << checks.physics.margin << ") "
            << verdict(checks.physics) << "\n";
  if (checks.closure.ran)
    out << std::scientific << std::setprecision(2) << "  closure of the law's balance: worst "
              << checks.closure.worst << " J, " << tol_name << " " << checks.closure.tol
              << " J (margin " << std::fixed << std::setprecision(3) << checks.closure.margin
              << ") " << verdict(checks.closure) << "; Pi = " << std::scientific
              << std::setprecision(3) << last.ledger.Pi << " J, W_rot = " << last.ledger.W_rot
              << " J\n";
  if (a.fast)
    out << std::setprecision(3) << std::defaultfloat << "  --fast: " << r.realTimeFactor()
              << "x real time at an energy residual of " << std::scientific << std::setprecision(2)
              << checks.physics.worst << " J (KE + PE_g - W_act - W_c - W_stop - W_body)\n";
  out << std::fixed << std::setprecision(3)
            << "  plausible (nothing through the floor, no joint past its limit by more than "
            << co.plausibility.limit_tolerance << ", no collapse, no foot sliding more than "
            << co.plausibility.slide << " m in stance): "
            << (checks.plausible.pass ? "yes" : "NO: " + checks.plausible.detail) << "\n";
  out << std::scientific << std::setprecision(2);
  out << "  contact subsystem bookkeeping W_c + W_body + dPE_contact + E_dissipated: "
            << an.contact_books << " J (not gated: docs/theory.md section 5, check 1)\n";
  if (an.walking) {
    const verify::WalkingAnalysis& w = *an.walking;
    out << std::fixed << std::setprecision(3) << "  tracking RMS error per leg [rad]:";
    for (size_t leg = 0; leg < feet.size(); ++leg)
      out << " " << feet[leg].name << "=" << w.tracking_rms[leg];
    const std::string peak_joint =
        w.peak_joint >= 0 ? simulation.model().joints()[w.peak_joint].name : "";
    out << "\n  peak |tau| " << w.peak_tau << " N m (" << peak_joint << "), peak |tau_pss| "
              << w.peak_tau_pss << " N m; max |roll|,|pitch| " << w.max_tilt * 180 / kPi
              << " deg; lowest trunk " << w.lowest_trunk / an.z_start * 100 << "% of start\n";
    out << "  stance phases per foot, touchdowns per phase / fraction of the phase loaded "
                 "(phases):";
    for (const verify::FootStance& f : w.stance) {
      out << " " << f.leg << "=";
      if (f.phases == 0)
        out << "-";
      else
        out << std::setprecision(2) << f.touchdowns_per_phase << "/" << std::setprecision(3)
                  << f.loaded_fraction << " (" << f.phases << ")";
    }
    out << std::fixed << std::setprecision(3) << "\n  walked " << w.dx << " m along x ("
              << w.dy << " m along y) in " << r.t_end << " s: " << w.speed << " m/s\n";
  }
  if (csv) {
    csv_file->commit();  // throws io::WriteError naming the file
    // The body shapes of the run, for `walker animate` (apps/animate.hpp).
    morph_file->stream() << model::toJson(morph) << "\n";
    morph_file->commit();
    out << "  wrote " << a.out << " and " << morphologyPathFor(a.out) << "\n";
  }
  // The exit status says whether the run finished and its own checks held.
  const bool checks_held = (checks.physics.pass || !checks.physics.gating) &&
                           (!checks.closure.ran || checks.closure.pass || !checks.closure.gating);
  const bool plausible = !checks.plausible.ran || checks.plausible.pass;
  if (!plausible)
    out << "  FAILED: the run is not physically plausible (exit status 1): "
              << checks.plausible.detail << "\n";
  if (!checks_held)
    out << "  FAILED: "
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
          out << "  hint: " << hint << "\n";
  if (!a.plot_dir.empty()) {
    PlotOptions po;
    po.right_legs = plotLegs(morph);
    po.pss_budget = a.run.pss_budget;
    po.kp_nominal = ho.law.gains.K_P.size() ? ho.law.gains.K_P[0] : 0;
    po.seen_label = !ho.sensing                         ? "seen by the law: exact"
                    : gaf == control::GafSource::pads    ? "pressure pads"
                    : gaf == control::GafSource::encoder ? "encoder estimate"
                                                         : "seen by the law: exact";
    const int status = plotRun(a.out, a.plot_dir, out, po);
    if (status != 0) return status;
  }
  if (!a.animate.empty()) {
    const int status = animateRun(a.out, a.animate, out);
    if (status != 0) return status;
  }
  return r.finished && checks_held && plausible ? 0 : 1;
}

int replayRow(const std::string& row_file, const std::string& csv, std::ostream& out) {
  const verify::Replay r = verify::replayFalsified(row_file, csv);
  out << "replayed " << row_file << ": " << r.row.law << " on " << r.row.family << ", "
            << (r.row.ok ? "finished" : "did not finish: " + r.row.error) << " at t = "
            << r.row.t_end << " s; gating " << (r.row.gating_passed ? "passed" : "failed")
            << "\n  robustness (" << r.claim << "): recorded " << std::setprecision(17)
            << r.recorded << ", replayed " << r.replayed << std::setprecision(6) << " ("
            << (r.reproduced ? "reproduced to the row's digits" : "NOT reproduced") << ")\n";
  if (!csv.empty()) out << "Wrote " << csv << "\n";
  return r.reproduced ? 0 : 1;
}

}  // namespace walker::apps
