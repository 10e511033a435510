// Tests of verification/checks/checks.cpp: the checks pass on the laws as built and catch
// deliberately wrong variants run through the same checks (a flipped sign in σ, a
// dropped -h_j, the wrong supply, a ledger term left out).  The variants exist only
// here, through HostOptions::evaluate_override and a mutated LawInfo; the command line
// cannot reach them.  (verify-level mutants, through the runner: test_mutants.cpp.)
#include <boost/test/unit_test.hpp>

#include <walker/verification/checks/checks.hpp>
#include <walker/verification/oracle/paper_claims.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;

namespace {

constexpr double kAccuracy = 1e-6;

struct Trial {
  control::LawId law;
  std::function<void(const control::LawParams&, const control::Measurement&,
                     const control::LawState&, control::Evaluation&)>
      variant;
  double duration = 0.3;
  /// rk-merson-fixed with this many steps per sample; 0: RK-Merson under error control.
  int substeps = 0;
};

// A short stance trial from the ci suite's stance family, sampled at 4 kHz (RK-Merson).
host::HostOptions hostOptions(const Trial& t) {
  host::HostOptions ho;
  ho.law.id = t.law;
  ho.law.gains = control::Gains::defaults(14);
  if (t.law == control::LawId::eq36) ho.law.pss.budget = 1.5;
  ho.mode = host::Mode::sampled;
  ho.rate_hz = 4000;
  ho.evaluate_override = t.variant;
  return ho;
}

std::vector<sim::Sample> run(const Trial& t, std::uint64_t seed) {
  const model::Morphology morph = model::preset("arachnid");
  const verify::Suite suite = verify::loadSuite("ci");
  const host::HostOptions ho = hostOptions(t);
  sim::SimOptions so;
  so.duration = t.duration;
  so.integrator = t.substeps ? sim::IntegratorKind::rk_merson_fixed : sim::IntegratorKind::rk_merson;
  so.substeps = t.substeps ? t.substeps : so.substeps;
  so.accuracy = kAccuracy;
  sim::Simulation simulation(morph, ho, so);
  verify::SplitMix64 rng(seed);
  const verify::InitialState x = verify::drawInitialState(suite.families[0], morph, rng);
  model::WalkerModel& m = simulation.model();
  SimTK::State& s = simulation.initialState();
  m.setPose(s, x.q, x.rpy[0], x.rpy[1], x.rpy[2], 0, 0);
  for (int k = 0; k < m.jointCount(); ++k) s.updU()[m.joints()[k].u] = x.qdot[k];
  std::vector<sim::Sample> samples;
  const sim::RunResult r = simulation.run([&](const sim::Sample& x) { samples.push_back(x); });
  BOOST_TEST_REQUIRE(r.finished, "seed " << seed << ": " << r.stop_reason);
  return samples;
}

verify::CheckOptions options(control::LawId id) {
  verify::CheckOptions o;
  o.accuracy = kAccuracy;
  o.law = hostOptions({id, nullptr}).law;
  o.mode = host::Mode::sampled;
  return o;
}

verify::TrialChecks check(const control::LawInfo& info, const std::vector<sim::Sample>& s) {
  return verify::runChecks(info, s, options(info.id), false, false);
}

// The run's whole step-doubling estimate of its energy balance E: Σ over the output
// intervals of |E's change by the (2h result - h result) of their hold intervals|.
double summedEstimate(const std::vector<sim::Sample>& samples) {
  double sum = 0;
  for (const sim::Sample& s : samples) sum += std::abs(sim::stepErrorSample(s).physicsEnergy());
  return sum;
}

// The PSS torque and the declared σ both flipped: the law is self-consistent, but its σ is
// no longer u_bᵀG_b, so the closure of (2) cannot hold.
void flippedSigma(const control::LawParams& p, const control::Measurement& m,
                  const control::LawState& s, control::Evaluation& e) {
  control::evaluate(p, m, s, e);
  e.tau -= 2 * e.tau_pss;
  e.tau_pss = -e.tau_pss;
  e.sigma = -e.sigma;
  e.sigma_applied = -e.sigma_applied;
}

}  // namespace

BOOST_AUTO_TEST_CASE(laws_as_built_pass_every_gating_check) {
  for (control::LawId id : control::paperLaws()) {
    const auto samples = run({id, nullptr}, 11);
    const verify::TrialChecks c = check(control::lawInfo(id), samples);
    BOOST_TEST_INFO(control::toString(id) << " seed 11: physics margin " << c.physics.margin
                    << ", closure margin " << c.closure.margin << " (worst " << c.closure.worst
                    << " J, tol " << c.closure.tol << " J)");
    BOOST_TEST(c.physics.pass);
    BOOST_TEST(c.closure.ran);
    BOOST_TEST(c.closure.pass);
    // Every check that applies to the law ran, and every one that gates passed: a check
    // that stopped running (ran false, its pass left true) fails here, as does a failing
    // gate.  Which apply, from the paper's claim: the passivity or the Lyapunov forms and
    // GAS (a stability claim's) by its kind, law36 for (36) alone; plausible needs the
    // robot's limits, and the expectation an experiment, neither given here.
    const control::Claim::Kind kind = verify::paperClaim(id).kind;
    for (const verify::CheckInfo& k : verify::kChecks) {
      const verify::CheckResult& r = c.*k.member;
      const std::string name = k.name;
      const bool applies = name == "law36"                       ? id == control::LawId::eq36
                           : name == "plausible"                 ? false
                           : name == "expectation"               ? false  // no experiment here
                           : name == "gas"                       ? kind == control::Claim::Kind::lyapunov
                           : name.rfind("passivity_", 0) == 0    ? kind == control::Claim::Kind::passivity
                           : name.rfind("lyapunov_", 0) == 0     ? kind == control::Claim::Kind::lyapunov
                                                                 : true;
      BOOST_TEST(r.ran == applies, name << (r.ran ? " ran" : " did not run") << ": " << r.detail);
      if (r.gating) BOOST_TEST(r.pass, name << ": " << r.detail);
    }
    BOOST_TEST(c.plausible.detail.rfind("not run: ", 0) == 0, c.plausible.detail);
    BOOST_TEST(c.gatingPassed());
  }
}

BOOST_AUTO_TEST_CASE(flipped_sigma_sign_is_caught) {
  const auto samples = run({control::LawId::eq2, flippedSigma}, 12);
  const verify::TrialChecks c = check(control::lawInfo(control::LawId::eq2), samples);
  BOOST_TEST(c.physics.pass);  // physics is still right: only the law is wrong
  BOOST_TEST(!c.closure.pass, "closure margin " << c.closure.margin);
  BOOST_TEST(!c.gatingPassed());
}

BOOST_AUTO_TEST_CASE(dropped_contact_cancellation_is_caught) {
  // (8) without its -h_j term (τ and τ_rest both): the closure ΔQ + D_j - Π = 0 fails by
  // the contact work the joints no longer cancel.
  auto dropped = [](const control::LawParams& p, const control::Measurement& m,
                    const control::LawState& s, control::Evaluation& e) {
    control::evaluate(p, m, s, e);
    e.tau += m.h_j;
    e.tau_rest += m.h_j;
  };
  const auto samples = run({control::LawId::eq8, dropped}, 13);
  const verify::TrialChecks c = check(control::lawInfo(control::LawId::eq8), samples);
  BOOST_TEST(c.physics.pass);
  BOOST_TEST(!c.closure.pass, "closure margin " << c.closure.margin);
}

BOOST_AUTO_TEST_CASE(wrong_supply_is_caught) {
  // (25)'s balance is supplied by W_rel; a law declaring W_c is caught by the claims check,
  // and the closure, judged by the paper's table, is not misled by the declaration.
  const auto samples = run({control::LawId::eq25, nullptr}, 14);
  control::LawInfo wrong = control::lawInfo(control::LawId::eq25);
  BOOST_TEST(check(wrong, samples).claims.pass);
  wrong.claim.closure_supply = control::Supply::W_c;
  const verify::TrialChecks c = check(wrong, samples);
  BOOST_TEST(!c.claims.pass);
  BOOST_TEST(c.claims.detail.find("closure_supply: declared W_c, paper W_rel") != std::string::npos,
             c.claims.detail);
  BOOST_TEST(c.closure.pass);
  BOOST_TEST(!c.gatingPassed());
  // The same balance with W_c as its supply does not close: what the claims check protects.
  BOOST_TEST(std::abs(verify::closureResidual(wrong.claim, samples.front(), samples.back())) >
             1e3 * c.closure.tol);
}

BOOST_AUTO_TEST_CASE(ledger_term_left_out_is_caught) {
  // (27) without W_rot in its balance, and without Π: each omission is caught.
  const auto samples = run({control::LawId::eq27, nullptr}, 15);
  control::LawInfo info = control::lawInfo(control::LawId::eq27);
  BOOST_TEST(check(info, samples).closure.pass);
  control::LawInfo no_rot = info;
  no_rot.claim.W_rot = false;
  BOOST_TEST(!check(no_rot, samples).claims.pass);
  BOOST_TEST(std::abs(verify::closureResidual(no_rot.claim, samples.front(), samples.back())) >
             1e-3);
  // Π left out: rebuild the samples' ledger without it.
  std::vector<sim::Sample> no_pi = samples;
  for (auto& s : no_pi) s.ledger.Pi = 0;
  BOOST_TEST(std::abs(samples.back().ledger.Pi) > 0);  // there was a Π to leave out
  BOOST_TEST(!check(info, no_pi).closure.pass);
}

BOOST_AUTO_TEST_CASE(physics_check_catches_a_missing_work_term) {
  const auto samples = run({control::LawId::eq22, nullptr}, 16);
  std::vector<sim::Sample> broken = samples;
  for (auto& s : broken) s.ledger.W_c = 0;  // contact work left out of the balance
  BOOST_TEST(check(control::lawInfo(control::LawId::eq22), samples).physics.pass);
  BOOST_TEST(!check(control::lawInfo(control::LawId::eq22), broken).physics.pass);
}

BOOST_AUTO_TEST_CASE(lyapunov_and_passivity_forms) {
  // A synthetic trajectory whose storage rises by 1 J while Π supplies exactly that
  // (through the actuators, so that physics balances): the literal claim fails, the
  // accounted one holds.
  std::vector<sim::Sample> s(11);
  for (int i = 0; i <= 10; ++i) {
    s[i].t = 0.1 * i;
    s[i].kinetic_energy = 2.0 + 0.1 * i;
    s[i].ledger.Pi = 0.1 * i;
    s[i].ledger.Pi_eps = 0.1 * i;  // Π from the ε regularisation, the PSS inactive
    s[i].ledger.W_act = 0.1 * i;
    s[i].ledger.Q_excess = 0.1 * i;  // every increase of V, as the host integrates it
    s[i].q = s[i].qdot = s[i].q_des = s[i].tau_pss = std::vector<double>(14, 0.0);
  }
  verify::CheckOptions o = options(control::LawId::eq8);
  o.mode = host::Mode::continuous;
  const verify::TrialChecks c = verify::runChecks(control::lawInfo(control::LawId::eq8), s, o,
                                                  false, false);
  BOOST_TEST(!c.lyapunov_literal.pass);
  BOOST_TEST(c.lyapunov_accounted.pass);
  BOOST_TEST(c.closure.pass);
  BOOST_TEST(std::abs(c.literal_deficit - 1.0) < 1e-12);
  // The literal form gates only when asked to.
  BOOST_TEST(c.gatingPassed());
  BOOST_TEST(!verify::runChecks(control::lawInfo(control::LawId::eq8), s, o, true, false)
                  .gatingPassed());
}

BOOST_AUTO_TEST_CASE(rates_check_sees_a_ledger_that_integrates_something_else) {
  // (10)'s ledger integrating A_j at 10 mW more than eᵀK_j e: the law's own rate is right,
  // what the ledger integrates is not.
  const auto samples = run({control::LawId::eq10, nullptr}, 17);
  const control::LawInfo& info = control::lawInfo(control::LawId::eq10);
  BOOST_TEST(check(info, samples).rates.pass);
  std::vector<sim::Sample> wrong = samples;
  for (auto& s : wrong) s.ledger_rate.A_j += 0.01;
  const verify::TrialChecks c = check(info, wrong);
  BOOST_TEST(!c.rates.pass, "rates margin " << c.rates.margin);
}

// rk-merson-fixed: fixed steps synchronised with the samples, tolerances from step doubling.

BOOST_AUTO_TEST_CASE(fixed_steps_report_their_energy_checks_without_gating) {
  // The estimate is not a bound (it falls short at touchdowns), so under fixed steps the
  // energy checks are reported against it and do not gate; the checks of recomputed
  // quantities (replay, measurement, PSS, rates, claims) gate as ever.
  for (control::LawId id : {control::LawId::eq22, control::LawId::eq27}) {
    const auto samples = run({id, nullptr, 0.3, 4}, 21);
    BOOST_TEST_REQUIRE(samples.back().has_step_error);
    const verify::TrialChecks c = check(control::lawInfo(id), samples);
    BOOST_TEST_INFO(control::toString(id) << ": physics " << c.physics.worst << " J against "
                    << c.physics.tol << " J");
    BOOST_TEST(!c.physics.gating);
    BOOST_TEST(!c.closure.gating);
    BOOST_TEST(c.replay.gating);
    BOOST_TEST(c.replay.pass);
    BOOST_TEST(c.measurement.pass);
    // The tolerance is the run's estimate (plus rounding), not the accuracy setting's rule,
    // and nothing wider: at the worst sample it is at most the whole run's estimate.
    const double whole = summedEstimate(samples);
    BOOST_TEST(whole > 0);
    BOOST_TEST(c.physics.tol <= whole + 1e-8, c.physics.tol << " J against " << whole << " J");
  }
}

BOOST_AUTO_TEST_CASE(fixed_steps_estimate_falls_with_the_step) {
  // RK-Merson is of order 4: a step 4x smaller gives an estimate far smaller (256x in the
  // asymptotic range; the trajectories differ, so only "much smaller" is asserted).
  auto estimate = [](int substeps) {
    return summedEstimate(run({control::LawId::eq22, nullptr, 0.3, substeps}, 22));
  };
  const double coarse = estimate(2), fine = estimate(8);
  BOOST_TEST(fine < coarse / 10, "estimate with 2 steps per sample " << coarse << " J, with 8 "
                                                                     << fine << " J");
}

BOOST_AUTO_TEST_CASE(fixed_steps_catch_a_wrong_law_a_wrong_ledger_and_a_missing_estimate) {
  // The flipped σ of flipped_sigma_sign_is_caught, under fixed steps: closure fails.
  const auto bad = run({control::LawId::eq2, flippedSigma, 0.3, 4}, 23);
  const verify::TrialChecks cb = check(control::lawInfo(control::LawId::eq2), bad);
  BOOST_TEST(cb.physics.pass);
  BOOST_TEST(!cb.closure.pass, "closure " << cb.closure.worst << " J against " << cb.closure.tol);
  BOOST_TEST(cb.closure.detail.find("did not close") != std::string::npos, cb.closure.detail);
  // Contact work left out of the ledger, on both trajectories alike (the samples and the
  // 2h - h differences): physics fails, the doubling does not absorb it.
  const auto samples = run({control::LawId::eq22, nullptr, 0.3, 4}, 24);
  std::vector<sim::Sample> no_wc = samples;
  for (auto& s : no_wc) {
    s.ledger.W_c = 0;
    for (auto& e : s.step_error) e.ledger.W_c = 0;
  }
  BOOST_TEST(check(control::lawInfo(control::LawId::eq22), samples).physics.pass);
  const verify::TrialChecks cw = check(control::lawInfo(control::LawId::eq22), no_wc);
  BOOST_TEST(!cw.physics.pass);
  BOOST_TEST(cw.physics.detail.find("energy balance drifted") != std::string::npos, cw.physics.detail);
  // The same run with its estimate zeroed fails: the tolerance is the integration error
  // the doubling measured, and the residual is really there.
  std::vector<sim::Sample> no_estimate = samples;
  for (auto& s : no_estimate) s.step_error = {};
  BOOST_TEST(!check(control::lawInfo(control::LawId::eq22), no_estimate).physics.pass);
}

BOOST_AUTO_TEST_CASE(fixed_steps_refuse_what_they_cannot_do_and_stop_on_the_grid) {
  const model::Morphology morph = model::preset("arachnid");
  auto message = [&](host::Mode mode, int substeps, double output_interval) -> std::string {
    host::HostOptions ho = hostOptions({control::LawId::eq22, nullptr});
    ho.mode = mode;
    sim::SimOptions so;
    so.integrator = sim::IntegratorKind::rk_merson_fixed;
    so.substeps = substeps;
    so.output_interval = output_interval;
    so.duration = 0.01;
    try {
      sim::Simulation simulation(morph, ho, so);
      simulation.run(nullptr);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  BOOST_TEST(message(host::Mode::continuous, 2, 0.01).find("mode is continuous") != std::string::npos);
  BOOST_TEST(message(host::Mode::sampled, 3, 0.01).find("substeps = 3") != std::string::npos);
  BOOST_TEST(message(host::Mode::sampled, 2, 3.3e-4).find("output interval = 0.00033") !=
             std::string::npos);
  // A duration that ends between two samples (4 kHz: 41.48 periods): 41 whole intervals of
  // 2 + 1 steps and a last one of 1 + 1, the run ends at the duration, and no control sample
  // is taken off the grid there (the last output holds the torque of t = 41 / 4000 s, so it
  // is not replayed as a sample instant).
  host::HostOptions ho = hostOptions({control::LawId::eq22, nullptr});
  sim::SimOptions so;
  so.integrator = sim::IntegratorKind::rk_merson_fixed;
  so.substeps = 2;
  so.output_interval = 0.0025;
  so.duration = 0.01037;
  sim::Simulation simulation(morph, ho, so);
  std::vector<sim::Sample> samples;
  const sim::RunResult r = simulation.run([&](const sim::Sample& x) { samples.push_back(x); });
  BOOST_TEST_REQUIRE(r.finished, r.stop_reason);
  BOOST_TEST(r.t_end == 0.01037);
  BOOST_TEST(r.steps == 41 * 3 + 2);
  BOOST_TEST(samples.back().t == 0.01037);
  BOOST_TEST(samples.back().step_error.size() == 2u);  // the intervals from 0.01 s on
  BOOST_TEST(!samples.back().replayed);
  BOOST_TEST(samples[samples.size() - 2].replayed);  // t = 0.01 s, a sample instant
}
