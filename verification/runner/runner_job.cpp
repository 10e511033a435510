// One job run in this process (runner_internal.hpp): its morphology and start, the
// simulation, the checks and the trial row; a map point's linearization.
#include <walker/verification/runner/runner.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <walker/core/constants.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/runner/falsify.hpp>
#include <walker/verification/runner/runner_internal.hpp>
#include <walker/verification/simulation/equilibrium.hpp>
#include <walker/verification/simulation/simulation.hpp>
#include <walker/verification/suite/stability_study.hpp>

namespace walker::verify {
namespace {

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

}  // namespace

TrialRow runJob(const Suite& suite, const model::Morphology& suite_morph, const Job& job,
                const JobRun& run) {
  control::LawInfo info = control::lawInfo(job.law);
  if (run.law_seam) run.law_seam(info);
  const RunConfig& cfg = job.config;
  const Family& family = detail::jobFamily(suite, job);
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
    if (info.claim.kind == control::Claim::Kind::lyapunov && cfg.spec.tier == Tier::ideal &&
        cfg.variant == Variant::none && cfg.spec.mechanics != model::Mechanics::rigid_feet)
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
  row.integrator_messages = effectiveIntegrator(cfg.spec) == sim::IntegratorKind::cpodes ? r.step_limit_returns : 0;
  row.ok = r.finished;
  if (!r.finished) row.error = r.stop_reason;
  row.interrupted = r.stop == sim::StopReason::interrupted;
  if (samples.size() >= 2) {
    co.accuracy = cfg.spec.accuracy;
    co.e_tol = suite.e_tol;
    co.u_tol = suite.u_tol;
    // The realistic robot's claims are margins and violation counts, not gates
    // (docs/theory.md section 5, tiers); the rest still gates: it tests the set-up, the
    // ledger and the host, which must hold whatever the sensors do.  A law made wrong on
    // purpose is not its equation: the checks that compare it with its equation or assume
    // its terms' signs report and do not gate (the rows' policies, check_table.cpp kChecks).
    co.realistic = cfg.spec.tier == Tier::realistic;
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

}  // namespace walker::verify
