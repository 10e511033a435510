#include <walker/verification/runner/runner.hpp>

#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <walker/core/constants.hpp>
#include <walker/core/json_reader.hpp>
#include <walker/io/files.hpp>
#include <walker/io/process.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/report/junit.hpp>
#include <walker/verification/report/report.hpp>
#include <walker/verification/runner/falsify.hpp>
#include <walker/verification/runner/messages.hpp>
#include <walker/verification/simulation/equilibrium.hpp>
#include <walker/verification/simulation/simulation.hpp>
#include <walker/verification/suite/stability_study.hpp>

namespace walker::verify {
namespace {

namespace fs = std::filesystem;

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

/// The morphology a configuration runs on: the contact's stiffness scaled and its
/// transition velocity replaced as the configuration says.
model::Morphology configuredMorphology(const model::Morphology& m, const RunConfig& c) {
  model::Morphology out = m;
  out.contact.stiffness *= c.stiffness_scale;
  if (c.transition_velocity) out.contact.transition_velocity = *c.transition_velocity;
  return out;
}

/// Puts a family's start into the simulation's initial State.  touching and standing:
/// the drawn pose, lifted or pressed in; equilibrium: the law's equilibrium with the drawn
/// joint offsets (x.q - posture), re-seated, then turned by the drawn yaw.  Then the drawn
/// speeds; under rotation-locked mechanics the base's rotation and its rate stay zero (the
/// constraint's).  `x` is updated to the State's actual pose (the record of the row).
EquilibriumResult applyInitialState(sim::Simulation& sim, const model::Morphology& morph,
                                    const Family& f, const RunSpec& spec, InitialState& x) {
  model::WalkerModel& m = sim.model();
  SimTK::State& s = sim.initialState();
  const bool locked = spec.mechanics == model::Mechanics::rotation_locked;
  if (locked) x.rpy[0] = x.rpy[1] = x.rpy[2] = 0, x.w[0] = x.w[1] = x.w[2] = 0;
  EquilibriumResult eq;
  if (f.start == Start::equilibrium) {
    std::vector<double> offsets(x.q.size());
    for (std::size_t k = 0; k < x.q.size(); ++k) offsets[k] = x.q[k] - morph.posture[k];
    eq = equilibriumStart(morph, spec, offsets, s);
    m.system().realize(s, SimTK::Stage::Position);
    const SimTK::Transform X = m.base().getBodyTransform(s);
    m.base().setQToFitTransform(
        s, SimTK::Transform(SimTK::Rotation(x.rpy[2], SimTK::ZAxis) * X.R(), X.p()));
    m.system().realize(s, SimTK::Stage::Position);
    const SimTK::Vec3 ypr = m.base().getBodyRotation(s).convertThreeAxesRotationToThreeAngles(
        SimTK::BodyRotationSequence, SimTK::ZAxis, SimTK::YAxis, SimTK::XAxis);
    for (int a = 0; a < 3; ++a) x.rpy[a] = ypr[2 - a];
    for (int k = 0; k < m.jointCount(); ++k) x.q[k] = s.getQ()[m.joints()[k].q];
  } else {
    const double press = f.start == Start::standing && x.lift == 0 ? m.staticPenetration() : 0.0;
    m.setPose(s, x.q, x.rpy[0], x.rpy[1], x.rpy[2], x.lift, press);
  }
  for (int i = 0; i < 3; ++i) {
    s.updU()[m.baseU() + i] = x.w[i];
    s.updU()[m.baseU() + 3 + i] = x.v[i];
  }
  for (int k = 0; k < m.jointCount(); ++k) s.updU()[m.joints()[k].u] = x.qdot[k];
  return eq;
}

/// The law of a negative control: the law with one term made wrong (suite.hpp Variant).
void applyVariant(Variant v, host::HostOptions& ho) {
  if (v == Variant::none) return;
  // damping_flipped: -K_D, in the torque and in the law's D_j alike.
  auto inner = ho.evaluate_override;
  ho.evaluate_override = [inner](const control::LawParams& p, const control::Measurement& m,
                                 const control::LawState& ls, control::Evaluation& e) {
    control::LawParams flipped = p;
    flipped.gains.K_D = -p.gains.K_D;
    if (inner)
      inner(flipped, m, ls, e);
    else
      control::evaluate(flipped, m, ls, e);
  };
}

/// What the ledger says about a literal failure, and how the trial ended.
void explain(const std::vector<sim::Sample>& samples, TrialRow& row) {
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
    fell = fell || s.trunk_pos[2] < 0.6 * z0 || std::abs(s.trunk_rpy[0]) > 20 * kPi / 180 ||
           std::abs(s.trunk_rpy[1]) > 20 * kPi / 180;
    peak = std::max(peak, s.max_abs_tau_pss);
  }
  const host::Ledger& L = last.ledger;
  row.explain = Explain{L.Pi, L.Pi_flight, L.Pi_partial, L.Pi_budget, L.Pi_eps, L.Pi_hold,
                        L.W_rot, L.U_plus, flight, fell};
  row.final.e_inf = last.e_inf;
  row.final.u_norm = last.u_norm;
  row.final.V0 = first.storage();
  row.final.VT = last.storage();
  row.final.V_ratio = first.storage() > 0 ? last.storage() / first.storage() : kNaN;
  row.final.trunk_height = last.trunk_pos[2];
  row.ledger = L;
  row.peak_tau_pss = peak;
}

std::string fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

std::string duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 90) return fixed(seconds, 0) + " s";
  return fixed(seconds / 60, 1) + " min";
}

// SIGINT/SIGTERM: the first signal stops the suite cleanly (the trials in flight end as
// "interrupted" and are not written); a second one ends the process at once, as the signal
// would, its temporary files removed.  The handlers are restored when the suite ends.
std::atomic<int> g_signal{0};
std::atomic<bool> g_cancel{false};
extern "C" void onSignal(int sig) {
  if (g_cancel.exchange(true)) {
    io::removeTemporaries();
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal.store(sig);
}

struct SignalGuard {
  struct sigaction old_int {}, old_term {};
  SignalGuard() {
    g_signal = 0;
    g_cancel = false;
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

/// The rows an earlier run in `dir` has done, for --resume: OUT/trials.partial.jsonl (an
/// interrupted run), else OUT/trials.jsonl (a finished one: `complete` is set).  Every row
/// must belong to `plan` (plan.hpp planMismatch) and to this version, and no job may come
/// twice; OUT/plan.json must be this plan, of this shard.  Throws std::invalid_argument
/// naming the file, the line and the first mismatch, before any job runs.
std::vector<TrialRow> readDone(const fs::path& dir, const Plan& plan, bool& complete,
                               std::vector<std::string>& notes) {
  complete = false;
  std::vector<TrialRow> rows;
  std::error_code ec;
  auto exists = [&](const fs::path& p) { return fs::exists(fs::symlink_status(p, ec)); };
  const fs::path partial = dir / "trials.partial.jsonl", finished = dir / "trials.jsonl",
                 plan_file = dir / "plan.json";
  const bool have_partial = exists(partial);
  if (!have_partial && !exists(finished)) return rows;
  const fs::path file = have_partial ? partial : finished;
  const std::string shard = std::to_string(plan.shard) + "/" + std::to_string(plan.shards);
  if (!exists(plan_file))
    throw std::invalid_argument("--resume: " + file.string() + " has no " + plan_file.string() +
                                " beside it (a run of an older version?): its rows cannot be "
                                "checked against a plan; rerun without --resume");
  Plan old;
  try {
    old = readPlan(plan_file);
  } catch (const RowError& e) {
    throw std::invalid_argument(std::string("--resume: ") + e.what());
  }
  if (old.shard != plan.shard || old.shards != plan.shards)
    throw std::invalid_argument(
        "--resume --shard " + shard + ": " + plan_file.string() + " is the plan of shard " +
        std::to_string(old.shard) + "/" + std::to_string(old.shards) + " (resume it with --shard " +
        std::to_string(old.shard) + "/" + std::to_string(old.shards) + ", or give another --out)");
  if (old.digest != plan.digest) {
    const std::string why = planDifference(plan, old);
    throw std::invalid_argument("--resume: " + plan_file.string() + " is another plan (digest " +
                                old.digest + "; this run's is " + plan.digest + "): " +
                                (why.empty() ? "the suite's jobs differ" : why));
  }
  std::vector<std::string> lines;
  {
    std::istringstream in(io::readRegularFile(file.string(), kMaxRunFileBytes));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(i + 1);
    TrialRow r;
    try {
      r = parseRow(lines[i], where);
    } catch (const RowError& e) {
      if (!have_partial || i + 1 != lines.size())
        throw std::invalid_argument(std::string("--resume: ") + e.what());
      notes.push_back(std::string("dropped the partial file's last line, cut short by the "
                                  "interruption: ") + e.what());
      continue;
    }
    if (r.version != WALKER_VERSION)
      throw std::invalid_argument("--resume: " + where + ": version " + r.version +
                                  ", but this is version " + WALKER_VERSION +
                                  " (rows of other code are not resumed)");
    const std::string m = planMismatch(r, plan);
    if (!m.empty())
      throw std::invalid_argument("--resume: " + where + ": " + m +
                                  " (the row does not belong to this run's plan)");
    rows.push_back(std::move(r));
  }
  try {
    refuseDuplicateRows(rows);
  } catch (const RowError& e) {
    throw std::invalid_argument(std::string("--resume: ") + e.what());
  }
  complete = !have_partial;
  return rows;
}

/// The JSON line of timing.jsonl.
std::string timingLine(const TrialRow& r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "{\"job\":%ld,\"wall_seconds\":%.6g}", r.job, r.wall_seconds);
  return buf;
}

}  // namespace

InitialState drawInitialState(const Family& f, const model::Morphology& m, SplitMix64& rng) {
  InitialState x;
  const auto joints = m.joints();
  const double tilt = f.tilt_deg * kPi / 180;
  for (std::size_t k = 0; k < joints.size(); ++k)
    x.q.push_back(std::clamp(m.posture[k] + rng.uniform(-f.joint_range, f.joint_range),
                             joints[k]->lower, joints[k]->upper));
  for (std::size_t k = 0; k < joints.size(); ++k)
    x.qdot.push_back(rng.uniform(-f.joint_rate, f.joint_rate));
  x.rpy[0] = rng.uniform(-tilt, tilt);
  x.rpy[1] = rng.uniform(-tilt, tilt);
  x.rpy[2] = rng.uniform(-kPi, kPi);
  for (double& w : x.w) w = rng.uniform(-f.base_rate, f.base_rate);
  for (double& v : x.v) v = rng.uniform(-f.base_speed, f.base_speed);
  x.lift = rng.uniform(f.lift_min, f.lift_max);
  return x;
}

RunSpec jobSpec(const Suite& suite, const model::Morphology& m, const Job& job,
                SplitMix64& rng) {
  const RunConfig& c = job.config;
  RunSpec spec;
  spec.law = job.law;
  spec.tier = c.tier;
  spec.mode = c.mode;
  spec.rate_hz = c.rate_hz;
  spec.pss = c.pss;
  spec.eps = c.eps;
  spec.pss_budget = control::lawEntry(job.law).state.needs_budget ? c.law36_budget : c.pss_budget;
  spec.gaf = c.gaf;
  spec.torque_scale = c.torque_scale;
  spec.integrator = c.integrator;
  spec.accuracy = c.accuracy;
  spec.duration = c.duration;
  spec.output_interval = c.output_interval;
  spec.max_steps = suite.max_steps;
  spec.max_wall_seconds = suite.max_wall_seconds;
  spec.mechanics = c.mechanics;
  spec.gains = configGains(suite, m, c);
  spec.law36 = suiteController(suite, m).law36;
  if (control::lawInfo(job.law).tracking) {
    // q_d = posture + a (sin(2π f t + φ) - sin φ), f and φ drawn per joint from the trial's
    // stream: the reference starts at the posture (where an equilibrium start stands every
    // foot on the ground) and moves from there.
    const int n = m.jointCount();
    Eigen::VectorXd q0(n), a(n), f(n), phi(n);
    for (int k = 0; k < n; ++k) {
      a[k] = c.track_amplitude ? *c.track_amplitude : suite.track_amplitude;
      f[k] = rng.uniform(suite.track_freq_min, suite.track_freq_max);
      phi[k] = rng.uniform(0, 2 * kPi);
      q0[k] = m.posture[k] - a[k] * std::sin(phi[k]);
    }
    spec.reference = std::make_shared<control::Sinusoids>(q0, a, f, phi);
  }
  return spec;
}

/// The linearization at the law's equilibrium for a job's specification.
LinearRecord linearRecord(const model::Morphology& morph, const RunSpec& spec) {
  LinearRecord l;
  l.ran = true;
  const StabilityPoint p = analyseStability(morph, spec);
  const bool feet = spec.mechanics == model::Mechanics::fixed_base ||
                    p.equilibrium.feet_loaded == morph.footCount();
  l.equilibrium = p.equilibrium.converged && feet;
  if (p.linear) {
    const LinearMode& m = p.linear->dominant();
    l.growth = m.growth_rate;
    l.frequency_hz = m.frequency_hz;
    if (!m.shape.empty()) l.mode = m.shape.front().first;
    l.verdict = p.linear->verdict();
  }
  return l;
}

/// A map point: the linearization alone, no simulation.
TrialRow mapRow(const Suite& suite, const model::Morphology& morph, const Job& job,
                TrialRow row) {
  SplitMix64 rng(job.seed);
  try {
    row.linear = linearRecord(morph, jobSpec(suite, morph, job, rng));
    row.ok = true;
  } catch (const std::exception& e) {
    row.error = std::string("linearization failed: ") + e.what();
  }
  row.gating_passed = true;  // a map is a finding
  return row;
}

const Family& jobFamily(const Suite& suite, const Job& job) {
  static const Family kMapFamily = [] {
    Family f;
    f.name = "map";
    return f;
  }();
  return job.study == Study::map ? kMapFamily : findFamily(suite, job.family);
}

TrialRow plannedRow(const Suite& suite, const model::Morphology& morph, const Job& job) {
  const RunConfig& cfg = job.config;
  const Family& family = jobFamily(suite, job);
  TrialRow row;
  row.job = job.index;
  row.suite = suite.name;
  row.master_seed = suite.master_seed;
  row.version = WALKER_VERSION;
  row.study = job.study;
  row.law = control::toString(job.law);
  row.law_origin = control::lawEntry(job.law).origin;
  row.mode = cfg.mode;
  row.pss = cfg.pss;
  row.eps = cfg.eps;
  if (cfg.mode == host::Mode::sampled) row.rate_hz = cfg.rate_hz;
  row.integrator = cfg.integrator;
  row.accuracy = cfg.accuracy;
  row.tier = cfg.tier;
  row.gaf = cfg.tier == Tier::realistic ? cfg.gaf : control::GafSource::exact;
  row.torque_scale = cfg.torque_scale;
  row.mechanics = model::toString(cfg.mechanics);
  row.start = toString(family.start);
  row.kp = cfg.kp ? *cfg.kp : kNaN;
  row.kd = cfg.kd ? *cfg.kd : kNaN;
  row.gains = gainsText(configGains(suite, morph, cfg), suiteController(suite, morph).law36);
  row.stiffness_scale = cfg.stiffness_scale;
  row.transition_velocity = cfg.transition_velocity ? *cfg.transition_velocity : kNaN;
  row.variant = toString(cfg.variant);
  row.family = job.family;
  row.trial = job.trial;
  row.seed = job.seed;
  row.settle = family.settle;
  if (job.falsify >= 0) {
    const FalsifySearch& f = suite.falsify.at(static_cast<std::size_t>(job.falsify));
    row.finding = enumToString(f.claim);
    row.experiment = f.experiment;
  }
  if (job.study != Study::map && job.experiment >= 0) {
    const Experiment& x = suite.experiments.at(static_cast<std::size_t>(job.experiment));
    row.experiment = x.name;
    row.finding = enumToString(x.claim);
    row.expect = enumToString(x.expect);
    row.isolates = x.isolates;
    row.if_holds = x.if_holds;
    row.if_fails = x.if_fails;
  }
  return row;
}

Plan makePlan(const Suite& suite, const model::Morphology& morph, const std::vector<Job>& jobs,
              const VerifyOptions& opt) {
  Plan p;
  p.suite = suite.name;
  p.master_seed = suite.master_seed;
  p.morphology = morph.name;
  p.morphology_digest = checksum(model::toJson(morph));
  p.shard = opt.shard;
  p.shards = opt.shards;
  nlohmann::ordered_json laws = nlohmann::ordered_json::array();
  for (control::LawId id : opt.laws) laws.push_back(control::toString(id));
  p.options = {{"suite", opt.suite},
               {"laws", laws},
               {"morphology", opt.morphology},
               {"trials", opt.trials},
               {"seed", opt.seed ? nlohmann::ordered_json(std::to_string(*opt.seed))
                                 : nlohmann::ordered_json(nullptr)},
               {"convergence", opt.convergence},
               {"controller", opt.controller}};
  for (const Job& j : jobs) p.jobs.push_back(planEntry(plannedRow(suite, morph, j)));
  p.digest = p.computeDigest();
  return p;
}

TrialRow runJob(const Suite& suite, const model::Morphology& suite_morph, const Job& job,
                const JobRun& run) {
  control::LawInfo info = control::lawInfo(job.law);
  if (run.law_seam) run.law_seam(info);
  const RunConfig& cfg = job.config;
  const Family& family = jobFamily(suite, job);
  const Experiment* experiment =
      job.experiment >= 0 ? &suite.experiments.at(static_cast<std::size_t>(job.experiment)) : nullptr;
  const model::Morphology morph = configuredMorphology(suite_morph, cfg);
  SplitMix64 rng(job.seed);
  InitialState x0 = drawInitialState(family, morph, rng);
  if (run.initial) x0 = *run.initial;
  TrialRow row = plannedRow(suite, morph, job);
  if (job.study == Study::map) return mapRow(suite, morph, job, row);
  if (job.study == Study::falsify) return falsifyJobRow(suite, suite_morph, job, row);

  std::vector<sim::Sample> samples;
  sim::RunResult r;
  CheckOptions co;
  try {
    const RunSpec spec = jobSpec(suite, morph, job, rng);
    // (A variant's law is not the spec's: its linearization would be the unchanged law's;
    // rigid feet have none: the linearization does not handle constraints.)
    if (info.claim.kind == control::Claim::Kind::lyapunov && cfg.tier == Tier::ideal &&
        cfg.variant == Variant::none && cfg.mechanics != model::Mechanics::rigid_feet)
      row.linear = linearRecord(morph, spec);
    RunSetup setup = runSetup(spec, morph.jointCount());
    host::HostOptions& ho = setup.host;
    applyVariant(cfg.variant, ho);
    if (run.host_seam) run.host_seam(ho);
    sim::Simulation simulation(morph, ho, setup.sim, setup.mechanics);
    simulation.setCancel(run.cancel);
    EquilibriumResult eq;
    eq.converged = true;
    if (run.exact_start) {
      SimTK::State& s0 = simulation.initialState();
      const auto& [q, u] = *run.exact_start;
      if (static_cast<int>(q.size()) != s0.getNQ() || static_cast<int>(u.size()) != s0.getNU())
        throw std::invalid_argument("the start state has " + std::to_string(q.size()) + " q and " +
                                    std::to_string(u.size()) + " u; the model " +
                                    std::to_string(s0.getNQ()) + " and " +
                                    std::to_string(s0.getNU()));
      for (int i = 0; i < s0.getNQ(); ++i) s0.updQ()[i] = q[static_cast<std::size_t>(i)];
      for (int i = 0; i < s0.getNU(); ++i) s0.updU()[i] = u[static_cast<std::size_t>(i)];
    } else {
      eq = applyInitialState(simulation, morph, family, spec, x0);
    }
    if (run.on_start) {
      const SimTK::State& s0 = simulation.initialState();
      run.on_start(std::vector<double>(&s0.getQ()[0], &s0.getQ()[0] + s0.getNQ()),
                   std::vector<double>(&s0.getU()[0], &s0.getU()[0] + s0.getNU()));
    }
    if (family.start == Start::equilibrium && !run.exact_start) {
      row.start_residual = eq.residual;
      row.start_feet_loaded = eq.feet_loaded;
      if (!eq.converged) throw sim::SimulationFailed("the equilibrium start failed: " + eq.message);
    }
    co.law = simulation.host().options().law;
    co.mode = ho.mode;
    co.torque_limits = ho.torque_limits;
    co.robot_energy = simulation.model().gravityPotential(simulation.model().standingState());
    co.settle = family.settle;
    co.plausibility = sim::plausibilityLimits(simulation.host(), simulation.model().standingState(),
                                              sim::bodyNames(morph));
    r = simulation.run([&](const sim::Sample& s) {
      samples.push_back(s);
      if (run.on_sample) run.on_sample(s);
    });
  } catch (const sim::SimulationFailed& e) {
    // Only a simulation that failed is a result of the trial; anything else (a bug, an
    // invariant, a configuration the suite should have refused) stops the run loudly.
    r.stop = sim::StopReason::set_up_failed;
    r.stop_reason = std::string("set-up failed: ") + e.what();
  } catch (const SimTK::Exception::Base& e) {
    r.stop = sim::StopReason::set_up_failed;
    r.stop_reason = std::string("set-up failed: ") + e.what();
  }
  row.initial.q = x0.q;
  row.initial.u = {x0.w[0], x0.w[1], x0.w[2], x0.v[0], x0.v[1], x0.v[2]};
  row.initial.u.insert(row.initial.u.end(), x0.qdot.begin(), x0.qdot.end());
  std::copy(x0.rpy, x0.rpy + 3, row.initial.base_rpy);
  row.initial.lift = x0.lift;
  row.t_end = r.t_end;
  row.steps = r.steps;
  row.wall_seconds = r.wall_seconds;
  row.integrator_messages = cfg.integrator == sim::IntegratorKind::cpodes ? r.step_limit_returns : 0;
  row.ok = r.finished;
  if (!r.finished) row.error = r.stop_reason;
  row.interrupted = r.stop == sim::StopReason::interrupted;
  if (samples.size() >= 2) {
    co.accuracy = cfg.accuracy;
    co.e_tol = suite.e_tol;
    co.u_tol = suite.u_tol;
    // The realistic robot's claims are margins and violation counts, not gates
    // (docs/theory.md section 5, tiers); the rest still gates: it tests the set-up, the
    // ledger and the host, which must hold whatever the sensors do.  A law made wrong on
    // purpose is not its equation: the checks that compare it with its equation or assume
    // its terms' signs report and do not gate (the rows' policies, checks.cpp kChecks).
    co.realistic = cfg.tier == Tier::realistic;
    co.negative_control = cfg.variant != Variant::none;
    if (experiment && experiment->expect != Expectation::none)
      co.expected = CheckOptions::Expected{experiment->claim == Finding::gas,
                                           experiment->expect == Expectation::holds,
                                           experiment->deficit_at_most, experiment->name,
                                           experiment->isolates};
    const TrialChecks c = runChecks(info, samples, co, suite.expect_literal.count(job.law) > 0,
                                    suite.expect_gas.count(job.law) > 0);
    for (std::size_t i = 0; i < checkTable().size(); ++i) {
      const CheckId id = static_cast<CheckId>(i);
      if (c.at(id).ran) row.checks[id] = c.at(id);
    }
    if (c.gas.ran) {
      row.gas = c.gas;
      row.final.convergence_time =
          c.gas.converged ? std::optional<double>(c.gas.time) : std::nullopt;
    }
    row.literal_deficit = c.literal_deficit;
    row.literal_deficit_settled = c.literal_deficit_settled;
    row.blew_up = c.blew_up;
    row.peak_energy = c.peak_energy;
    row.robot_energy = co.robot_energy;
    explain(samples, row);
    row.robustness = robustnessOf(c, suite.e_tol, row.final.u_norm, suite.u_tol, info.tracking,
                                  row.final.V0, row.final.VT);
    row.gating_passed = r.finished && c.gatingPassed();
  }
  return row;
}

Suite effectiveSuite(const VerifyOptions& opt) {
  Suite s = loadSuite(opt.suite);
  if (!opt.morphology.empty()) s.morphology = opt.morphology;
  if (!opt.laws.empty()) {
    s.laws = opt.laws;
    std::vector<control::LawId> conv;
    for (auto id : s.convergence.laws)
      if (std::find(opt.laws.begin(), opt.laws.end(), id) != opt.laws.end()) conv.push_back(id);
    s.convergence.laws = conv;
  }
  if (!opt.laws.empty())
    for (Experiment& e : s.experiments) {
      std::vector<control::LawId> kept;
      for (auto id : e.laws)
        if (std::find(opt.laws.begin(), opt.laws.end(), id) != opt.laws.end()) kept.push_back(id);
      e.laws = kept;
    }
  if (opt.trials >= 0) {
    for (Family& f : s.families) f.trials = opt.trials;
    for (Experiment& e : s.experiments) e.trials = opt.trials;
  }
  if (opt.seed) s.master_seed = *opt.seed;
  if (!opt.morphology.empty()) s.morphology = opt.morphology;
  if (!opt.controller.empty()) {
    // verify --controller replaces the suite's controller (parsed for the robot later:
    // resolveController).
    s.controller_source = opt.controller;
    s.controller_text.clear();
    s.controller.reset();
    if (auto problem = json::readFile(opt.controller, "a readable controller JSON file",
                                      s.controller_text)) {
      json::ReadLog log;
      log.report(problem->path, problem->value, problem->expected);
      json::throwIfIssues(log, opt.controller, "controller file");
    }
  }
  if (!opt.convergence) s.convergence.laws.clear();
  return s;
}

std::optional<Plan> recomputePlan(const Plan& recorded, std::string& why) {
  try {
    const nlohmann::ordered_json& o = recorded.options;
    VerifyOptions opt;
    opt.suite = o.at("suite").get<std::string>();
    for (const auto& id : o.at("laws")) opt.laws.push_back(control::parseLawId(id.get<std::string>()));
    opt.morphology = o.at("morphology").get<std::string>();
    opt.trials = o.at("trials").get<int>();
    if (!o.at("seed").is_null()) opt.seed = std::stoull(o.at("seed").get<std::string>());
    opt.convergence = o.at("convergence").get<bool>();
    opt.controller = o.value("controller", "");
    opt.shard = recorded.shard;
    opt.shards = recorded.shards;
    Suite suite = effectiveSuite(opt);
    const model::Morphology morph = model::loadMorphology(suite.morphology);
    resolveController(suite, morph);
    return makePlan(suite, morph, planJobs(suite), opt);
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
}

double jobWallBudget(const Suite& suite, const Job& job) {
  const double trial = 2 * suite.max_wall_seconds + 2;
  if (job.falsify < 0) return trial;
  // A falsification search: its two methods' trials one after the other.
  return 2.0 * suite.falsify.at(static_cast<std::size_t>(job.falsify)).budget * trial;
}

std::vector<std::string> workerArguments(const VerifyOptions& opt, long job,
                                         const std::string& row_file) {
  std::vector<std::string> a{"--suite", opt.suite};
  if (!opt.laws.empty()) {
    std::string list;
    for (control::LawId id : opt.laws) list += std::string(list.empty() ? "" : ",") + control::toString(id);
    a.insert(a.end(), {"--laws", list});
  }
  if (!opt.morphology.empty()) a.insert(a.end(), {"--morphology", opt.morphology});
  if (opt.trials >= 0) a.insert(a.end(), {"--trials", std::to_string(opt.trials)});
  if (opt.seed) a.insert(a.end(), {"--seed", std::to_string(*opt.seed)});
  if (!opt.convergence) a.push_back("--no-convergence");
  if (!opt.controller.empty()) a.insert(a.end(), {"--controller", opt.controller});
  a.insert(a.end(), {"--job", std::to_string(job), "--row", row_file});
  return a;
}

int runWorker(const std::vector<std::string>& args) {
  // A worker does not outlive the runner that started it: a runner killed (SIGKILL, a
  // second interrupt, a crash) takes its jobs with it.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  VerifyOptions opt;
  std::optional<long> job;
  std::string row_file;
  auto whole = [](const std::string& key, const std::string& v, long long lo) {
    long long x = 0;
    std::size_t used = 0;
    try {
      x = std::stoll(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size() || v.empty() || x < lo)
      throw std::invalid_argument("verify-worker: " + key + " '" + v +
                                  "': expected a whole number >= " + std::to_string(lo));
    return x;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& key = args[i];
    if (key == "--no-convergence") {
      opt.convergence = false;
      continue;
    }
    if (i + 1 >= args.size())
      throw std::invalid_argument("verify-worker: " + key + " needs a value (or is unknown)");
    const std::string& v = args[++i];
    if (key == "--suite") {
      opt.suite = v;
    } else if (key == "--laws") {
      std::stringstream ss(v);
      for (std::string id; std::getline(ss, id, ',');) opt.laws.push_back(control::parseLawId(id));
    } else if (key == "--morphology") {
      opt.morphology = v;
    } else if (key == "--controller") {
      opt.controller = v;
    } else if (key == "--trials") {
      opt.trials = static_cast<int>(whole(key, v, 0));
    } else if (key == "--seed") {
      std::size_t used = 0;
      try {
        opt.seed = std::stoull(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || v.empty() || v[0] == '-')
        throw std::invalid_argument("verify-worker: --seed '" + v +
                                    "': expected a whole number in [0, 2^64)");
    } else if (key == "--job") {
      job = whole(key, v, 0);
    } else if (key == "--row") {
      row_file = v;
    } else {
      throw std::invalid_argument("verify-worker: unknown argument '" + key + "'");
    }
  }
  if (!job || row_file.empty())
    throw std::invalid_argument("verify-worker: --job N and --row FILE are required");
  Suite suite = effectiveSuite(opt);
  const model::Morphology morph = model::loadMorphology(suite.morphology);
  requireSuiteRobot(morph);
  resolveController(suite, morph);
  const std::vector<Job> all = planJobs(suite);
  if (*job >= static_cast<long>(all.size()))
    throw std::invalid_argument("verify-worker: --job " + std::to_string(*job) +
                                ": the suite has jobs 0.." + std::to_string(all.size() - 1));
  const Plan plan = makePlan(suite, morph, all, opt);
  TrialRow row = runJob(suite, morph, all[static_cast<std::size_t>(*job)]);
  row.jobs_total = static_cast<long>(all.size());
  row.plan = plan.digest;
  io::writeFileAtomically(row_file, toJsonLine(row) + "\n");
  return 0;
}

int runVerify(const VerifyOptions& opt, std::ostream& out) {
  if (opt.shards < 1 || opt.shard < 0 || opt.shard >= opt.shards)
    throw std::invalid_argument("shard " + std::to_string(opt.shard) + "/" +
                                std::to_string(opt.shards) + ": expected i/K with 0 <= i < K");
  if (opt.threads < 0)
    throw std::invalid_argument("threads = " + std::to_string(opt.threads) + ": expected >= 0");
  if (opt.job && opt.resume)
    throw std::invalid_argument("--job and --resume: rerun one job, or resume a run, not both");
  if (!opt.worker.empty() && (opt.seams.host_seam || opt.seams.law_seam))
    throw std::invalid_argument("worker processes and the test seams: the seams run in this "
                                "process only");
  Suite suite = effectiveSuite(opt);
  const model::Morphology morph = model::loadMorphology(suite.morphology);
  requireSuiteRobot(morph);
  resolveController(suite, morph);
  const std::vector<Job> all = planJobs(suite);
  for (const Job& j : all)  // bad suites fail before running
    if (j.study != Study::map) findFamily(suite, j.family);
  const fs::path dir = opt.out_dir;
  TrialRow identity;
  identity.suite = suite.name;
  identity.master_seed = suite.master_seed;
  identity.version = WALKER_VERSION;
  identity.jobs_total = static_cast<long>(all.size());
  const Plan plan = makePlan(suite, morph, all, opt);
  auto stamp = [&](TrialRow& r) {
    r.jobs_total = identity.jobs_total;
    r.plan = plan.digest;
  };

  // One job again, with its trajectory: the worst trial of a report can be looked at.
  if (opt.job) {
    if (*opt.job < 0 || *opt.job >= static_cast<long>(all.size()))
      throw std::invalid_argument("--job " + std::to_string(*opt.job) + ": the suite has jobs 0.." +
                                  std::to_string(all.size() - 1));
    io::ensureWritableDirectory(dir);
    const io::DirectoryLock lock(dir, "walker verify --job " + std::to_string(*opt.job));
    const Job& job = all[static_cast<std::size_t>(*opt.job)];
    std::ostringstream csv;
    std::unique_ptr<sim::CsvWriter> writer;
    std::unique_ptr<model::WalkerModel> layout;  // the CSV's column names
    layout = std::make_unique<model::WalkerModel>(morph);
    layout->finalize();
    writer = std::make_unique<sim::CsvWriter>(csv, *layout);
    JobRun run = opt.seams;
    run.on_sample = [&](const sim::Sample& s) { writer->write(s); };
    TrialRow row = runJob(suite, morph, job, run);
    stamp(row);
    const std::string stem = "job-" + std::to_string(job.index);
    io::writeFileAtomically(dir / (stem + ".csv"), csv.str());
    io::writeFileAtomically(dir / (stem + ".jsonl"), toJsonLine(row) + "\n");
    out << "job " << job.index << ": " << row.law << ", " << toString(row.study) << ", family " << row.family
        << ", trial " << row.trial << ", seed " << row.seed << ": "
        << (row.ok ? "finished" : "ERROR: " + row.error) << "\n";
    for (CheckId id : row.checks.ids()) {
      const CheckResult& c = *row.findCheck(id);
      out << "  " << checkInfo(id).name << ": " << (c.pass ? "pass" : "FAIL") << " (margin " << c.margin
          << (c.gating ? ", gating" : "") << ")" << (c.detail.empty() ? "" : ": " + c.detail)
          << "\n";
    }
    if (!control::isBuiltinLaw(job.law)) out << "  " << registeredLawNote(job.law) << "\n";
    out << "Wrote " << (dir / (stem + ".csv")).string() << " (trajectory) and "
        << (dir / (stem + ".jsonl")).string() << " (row)\n";
    return row.gating_passed ? 0 : 1;
  }

  std::vector<Job> jobs;
  for (const Job& j : all)
    if (j.index % opt.shards == opt.shard) jobs.push_back(j);

  io::ensureWritableDirectory(dir);
  const io::DirectoryLock lock(dir, "walker verify --suite " + suite.name);
  // The JUnit file is opened now, so that a target it cannot be (a device, a directory)
  // is refused before the suite runs.
  std::optional<io::AtomicFile> junit_file;
  if (!opt.junit.empty()) junit_file.emplace(opt.junit);
  const fs::path partial_file = dir / "trials.partial.jsonl";
  std::vector<std::string> notes;
  std::vector<TrialRow> done;
  if (opt.resume) {
    bool complete = false;
    done = readDone(dir, plan, complete, notes);
    std::set<long> have;
    for (const TrialRow& r : done) have.insert(r.job);
    std::vector<Job> rest;
    for (const Job& j : jobs)
      if (!have.count(j.index)) rest.push_back(j);
    if (complete && rest.empty()) {
      out << "nothing to resume: " << (jobs.size() == 1 ? "the " : "all ") << jobs.size()
          << (jobs.size() == 1 ? " job is" : " jobs are") << " done ("
          << (dir / "trials.jsonl").string() << ")\n";
      return 0;
    }
    jobs = rest;
    notes.push_back("resumed: " + std::to_string(done.size()) + " rows from an earlier run, " +
                    std::to_string(jobs.size()) + " jobs run now");
  }
  // The plan first: merge and a later --resume check every row against it.
  writePlan(plan, dir / "plan.json");
  // Nothing of an older run may stand beside the new rows.
  for (const char* stale : {"summary.json", "report.md", "trials.jsonl", "timing.jsonl"}) {
    std::error_code ec;
    fs::remove(dir / stale, ec);
  }
  // The partial file holds the rows already done (resume) and then the new ones.
  {
    std::string text;
    for (const TrialRow& r : done) text += r.text + "\n";
    io::writeFileAtomically(partial_file, text);
  }
  std::ofstream partial(partial_file, std::ios::app);

  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = static_cast<int>(std::max<std::size_t>(
      1, std::min<std::size_t>(jobs.size(), opt.threads > 0 ? opt.threads : hw)));
  double sim_seconds = 0;
  for (const Job& j : jobs) sim_seconds += j.config.duration;
  // The pace measured on this project's 2-core machine, about 0.5 simulated seconds per
  // wall second per thread across the laws; the estimate is refined from the first jobs.
  constexpr double kPace = 0.5;
  char line[300];
  std::snprintf(line, sizeof line,
                "walker verify: suite %s, %zu job%s (%.0f simulated s) on %d thread%s; about "
                "%s at the usual pace\n",
                suite.name.c_str(), jobs.size(), jobs.size() == 1 ? "" : "s", sim_seconds,
                threads, threads == 1 ? "" : "s",
                duration(sim_seconds / kPace / threads).c_str());
  out << line << std::flush;

  SignalGuard signals;
  std::vector<TrialRow> rows(jobs.size());
  std::vector<bool> have(jobs.size(), false);
  std::atomic<std::size_t> next{0}, finished{0};
  std::atomic<double> sim_done{0};
  std::atomic<bool> write_failed{false};
  std::mutex io;
  long unattributed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  StderrCapture capture(opt.verbose, [&](double, const std::string&) {
    std::lock_guard<std::mutex> lock(io);
    ++unattributed;  // counted per trial from the integrator's own statistics
  });
  const bool tty = ::isatty(2);
  auto progressLine = [&](bool final) {
    const std::size_t k = finished;
    const double el = elapsed();
    const double pace = sim_done > 0 ? sim_done / el : kPace * threads;
    const double eta = (sim_seconds - sim_done) / std::max(pace, 1e-9);
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s[%zu/%zu] %s elapsed, ETA %s%s", tty ? "\r" : "", k,
                  jobs.size(), duration(el).c_str(), final ? "0 s" : duration(eta).c_str(),
                  tty ? "    " : "\n");
    capture.write(buf);
  };
  std::atomic<bool> all_done{false};
  std::thread progress;
  if (opt.progress) {
    progress = std::thread([&] {
      double last = 0;
      while (!all_done) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        const double el = elapsed();
        if (el - last >= (tty ? 1.0 : 10.0)) {
          progressLine(false);
          last = el;
        }
      }
    });
  }
  // A job in a process of its own (VerifyOptions::worker): its row, or nothing when the
  // run was interrupted (not a result).
  auto inWorker = [&](const Job& job) -> std::optional<TrialRow> {
    const double budget = jobWallBudget(suite, job);
    const fs::path row_file = dir / (".worker-job-" + std::to_string(job.index) + ".jsonl");
    std::vector<std::string> argv = opt.worker;
    for (std::string& a : workerArguments(opt, job.index, row_file.string()))
      argv.push_back(std::move(a));
    io::ProgramOptions po;
    po.capture_output = true;
    po.timeout_seconds = budget;
    po.cancel = &g_cancel;
    const io::ProgramResult pr = io::runProgram(argv, po);
    std::error_code ec;
    std::string text;
    if (pr.ok()) {
      try {
        text = io::readRegularFile(row_file.string(), kMaxRunFileBytes);
      } catch (const std::exception& e) {
        text.clear();
      }
    }
    fs::remove(row_file, ec);
    if (opt.verbose && !pr.output.empty()) capture.write(pr.output);
    // Killed on interrupt, or by the terminal's SIGINT that reached this process too.
    if (pr.cancelled) return std::nullopt;
    if (pr.signal == SIGINT || pr.signal == SIGTERM) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (g_cancel) return std::nullopt;
    }
    TrialRow row;
    std::string failure;
    if (pr.ok()) {
      try {
        row = parseRow(text, "the row of job " + std::to_string(job.index) + "'s worker");
        const std::string m = planMismatch(row, plan);
        if (!m.empty()) failure = "the worker's row is not the job's: " + m;
      } catch (const RowError& e) {
        failure = std::string("the worker's row: ") + e.what();
      }
    } else if (pr.timed_out) {
      failure = "killed at its wall budget (" + fixed(budget, 1) +
                " s: twice the suite's max_wall_seconds plus 2 s)";
    } else {
      std::string last = pr.output;
      while (!last.empty() && last.back() == '\n') last.pop_back();
      if (const auto nl = last.rfind('\n'); nl != std::string::npos) last = last.substr(nl + 1);
      failure = "its worker process ended with " + pr.describe() +
                (last.empty() ? "" : ": " + last.substr(0, 300));
    }
    if (!failure.empty()) {
      row = plannedRow(suite, morph, job);
      stamp(row);
      row.ok = false;
      row.error = failure;
      row.gating_passed = false;
      row.text.clear();
    }
    row.wall_seconds = pr.wall_seconds;
    return row;
  };
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size() && !g_cancel; i = next++) {
      TrialRow row;
      if (!opt.worker.empty()) {
        std::optional<TrialRow> r = inWorker(jobs[i]);
        if (!r) break;  // interrupted: not a result
        row = std::move(*r);
      } else {
        JobRun run = opt.seams;
        run.cancel = &g_cancel;
        row = runJob(suite, morph, jobs[i], run);
        stamp(row);
        if (row.interrupted) break;  // not a result
      }
      std::lock_guard<std::mutex> lock(io);
      partial << toJsonLine(row) << "\n" << std::flush;
      if (!partial) {
        write_failed = true;
        g_cancel = true;
        break;
      }
      rows[i] = std::move(row);
      have[i] = true;
      sim_done = sim_done + jobs[i].config.duration;
      ++finished;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      notes.push_back("could start only " + std::to_string(t) + " of " + std::to_string(threads) +
                      " threads (" + e.what() + ")");
      break;
    }
  }
  if (pool.empty()) worker();  // no thread could start: run the jobs here
  for (auto& t : pool) t.join();
  all_done = true;
  if (progress.joinable()) progress.join();
  if (opt.progress) {
    progressLine(true);
    if (tty) capture.write("\n");
  }
  partial.close();

  std::vector<TrialRow> result = done;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (have[i]) result.push_back(rows[i]);
  std::sort(result.begin(), result.end(),
            [](const TrialRow& a, const TrialRow& b) { return a.job < b.job; });
  const double wall = elapsed();
  if (write_failed)
    throw std::runtime_error("cannot write " + partial_file.string() + " (disk full?): the " +
                             std::to_string(result.size()) + " rows written before are kept "
                             "in it; free space and rerun with --resume");
  const bool interrupted = g_signal != 0;
  long messages = 0;
  for (const TrialRow& r : result) messages += r.integrator_messages;
  report::ReportOptions ro;
  ro.notes = notes;
  for (control::LawId id : suite.laws)
    if (!control::isBuiltinLaw(id)) ro.notes.push_back(registeredLawNote(id));
  std::snprintf(line, sizeof line, "Ran %zu trials in %.1f s on %d thread(s) (%.2f trials/s)%s.",
                result.size() - done.size(), wall, threads,
                (result.size() - done.size()) / std::max(wall, 1e-9),
                opt.shards > 1 ? (", shard " + std::to_string(opt.shard) + "/" +
                                  std::to_string(opt.shards)).c_str()
                               : "");
  ro.notes.push_back(line);
  if (interrupted) {
    ro.notes.push_back("INTERRUPTED by signal " + std::to_string(g_signal.load()) + ": " +
                       std::to_string(result.size()) + " of " +
                       std::to_string(jobs.size() + done.size()) +
                       " jobs done; rerun with --resume to run the rest");
    ro.interrupted = true;
  }
  if (unattributed > 0 && !opt.verbose)
    ro.notes.push_back("the integrators printed " + std::to_string(unattributed) +
                       " messages (captured, not shown; --verbose shows them)");
  // Complete: every row in job order, the timing beside them; the partial file goes.
  if (!interrupted) {
    std::string text, timing;
    for (const TrialRow& r : result) {
      text += (r.text.empty() ? toJsonLine(r) : r.text) + "\n";
      if (std::isfinite(r.wall_seconds)) timing += timingLine(r) + "\n";
    }
    io::writeFileAtomically(dir / "trials.jsonl", text);
    io::writeFileAtomically(dir / "timing.jsonl", timing);
    std::error_code ec;
    fs::remove(partial_file, ec);
  }
  // Rows as read back (their text is what the report and merge see).
  std::vector<TrialRow> parsed;
  for (const TrialRow& r : result) {
    TrialRow p =
        parseRow(r.text.empty() ? toJsonLine(r) : r.text, "row of job " + std::to_string(r.job));
    p.wall_seconds = r.wall_seconds;
    parsed.push_back(std::move(p));
  }
  const report::Json summary = report::writeReport(parsed, dir, ro);
  if (junit_file) {
    junit_file->stream() << junitXml(parsed);
    junit_file->commit();
  }
  report::printSummaryTable(summary, out);
  out << line << "\n";
  if (messages > 0)
    out << "CPodes hit its step limit " << messages << " times (" << sim::kInternalStepLimit
        << " steps without reaching the next output); the trials recovered or are error rows.\n";
  out << "Wrote " << dir.string() << "/" << (interrupted ? "trials.partial.jsonl" : "trials.jsonl")
      << ", summary.json, report.md" << (opt.junit.empty() ? "" : ", " + opt.junit) << "\n";
  if (interrupted) return 130;
  return summary.value("gating_passed", false) ? 0 : 1;
}

}  // namespace walker::verify
