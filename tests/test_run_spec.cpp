// Tests of verification/simulation/run_spec.cpp: the one builder of a run's host and integrator
// options, and that a suite job's configuration reaches it.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

#include <walker/verification/runner/runner.hpp>
#include <walker/verification/simulation/run_spec.hpp>

using namespace walker;
using verify::RunSpec;
using verify::Tier;

namespace {

const verify::Job* firstJob(const std::vector<verify::Job>& jobs, const std::string& experiment,
                            const verify::Suite& suite) {
  for (const verify::Job& j : jobs)
    if (j.experiment >= 0 && suite.experiments[j.experiment].name == experiment) return &j;
  return nullptr;
}

}  // namespace

// A job's configuration reaches its run: the suite's run for a main trial, an experiment's
// changes (gains, mechanics, mode, ε, the reference's amplitude) for its jobs, and a map
// point's gains.
BOOST_AUTO_TEST_CASE(a_jobs_configuration_reaches_its_run) {
  const verify::Suite suite = verify::loadSuite("ci");
  const model::Morphology m = model::loadMorphology(suite.morphology);
  const int n = m.jointCount();
  const std::vector<verify::Job> jobs = verify::planJobs(suite);
  const control::Gains defaults = control::Gains::defaults(n);
  auto setup = [&](const verify::Job& j) {
    verify::SplitMix64 rng(j.seed);
    return verify::runSetup(verify::jobSpec(suite, m, j, rng), n);
  };
  const verify::RunSetup main = setup(jobs.front());
  BOOST_TEST(main.host.law.gains.K_P == defaults.K_P);
  BOOST_TEST(main.host.law.gains.K_D == defaults.K_D);
  BOOST_TEST((main.mechanics == model::Mechanics::compliant));
  BOOST_TEST((main.host.mode == suite.run.spec.mode));
  BOOST_TEST(main.host.rate_hz == suite.run.spec.rate_hz);

  // An experiment's run: what the suite file says it changes (read from the suite, not
  // restated here), and the defaults where it changes nothing.
  const verify::Job* damped = firstJob(jobs, "damped", suite);
  BOOST_TEST_REQUIRE(damped != nullptr);
  const verify::RunConfig& damped_run = suite.experiments[damped->experiment].run;
  BOOST_TEST_REQUIRE(damped_run.kd.has_value());
  BOOST_TEST(!damped_run.kp.has_value());
  const verify::RunSetup d = setup(*damped);
  BOOST_TEST(d.host.law.gains.K_D == Eigen::VectorXd::Constant(n, *damped_run.kd));
  BOOST_TEST(*damped_run.kd != defaults.K_D[0]);  // a change the run can show
  BOOST_TEST(d.host.law.gains.K_P == defaults.K_P);
  BOOST_TEST((d.host.mode == damped_run.spec.mode));
  BOOST_TEST((d.sim.integrator == damped_run.spec.integrator));
  BOOST_TEST(d.sim.duration == damped_run.spec.duration);
  BOOST_TEST(d.sim.accuracy == damped_run.spec.accuracy);

  const verify::Job* locked = firstJob(jobs, "fixed-base-passivity", suite);
  BOOST_TEST_REQUIRE(locked != nullptr);
  BOOST_TEST((setup(*locked).mechanics == model::Mechanics::fixed_base));

  // The reference of a tracking law: the suite's amplitude, or the experiment's 0.
  const verify::Job* still = firstJob(jobs, "damped-regulation", suite);
  BOOST_TEST_REQUIRE(still != nullptr);
  const verify::RunSetup r = setup(*still);
  BOOST_TEST_REQUIRE(r.host.reference != nullptr);
  Eigen::VectorXd q(n), qd(n);
  r.host.reference->evaluate(0.37, q, qd);
  for (int k = 0; k < n; ++k) BOOST_TEST(q[k] == m.posture[k]);
  const verify::Job* moving = firstJob(jobs, "damped", suite);
  const verify::Job* tracking = nullptr;
  for (const verify::Job& j : jobs)
    if (j.experiment == moving->experiment && j.law == control::LawId::eq27) tracking = &j;
  BOOST_TEST_REQUIRE(tracking != nullptr);
  setup(*tracking).host.reference->evaluate(0.37, q, qd);
  BOOST_TEST((q - Eigen::Map<const Eigen::VectorXd>(m.posture.data(), n)).cwiseAbs().maxCoeff() > 1e-3);

  // Map points: their gains, nothing else changed; one job per grid point of each map.
  std::size_t maps = 0;
  for (const verify::Job& j : jobs) {
    if (j.study != verify::Study::map) continue;
    ++maps;
    const verify::RunSetup p = setup(j);
    BOOST_TEST(p.host.law.gains.K_P[0] == *j.config.kp);
    BOOST_TEST(p.host.law.gains.K_D[0] == *j.config.kd);
  }
  std::size_t grid = 0;
  for (const verify::StabilityMap& map : suite.maps) grid += static_cast<std::size_t>(map.kp_n * map.kd_n);
  BOOST_TEST(grid > 0u);
  BOOST_TEST(maps == grid);
}

BOOST_AUTO_TEST_CASE(the_realistic_tier_is_sampled_with_limits_and_sensors) {
  RunSpec spec;
  spec.tier = Tier::realistic;
  spec.mode = host::Mode::continuous;  // the tier overrides it
  spec.gaf = control::GafSource::pads;
  spec.sensors.encoder_bits = 10;
  spec.torque_scale = 0.5;
  const verify::RunSetup s = verify::runSetup(spec, 14);
  BOOST_TEST((s.host.mode == host::Mode::sampled));
  BOOST_TEST(s.host.torque_limits);
  BOOST_TEST(s.host.torque_scale == 0.5);
  BOOST_TEST(s.host.sensing);
  BOOST_TEST((s.host.sensors.gaf == control::GafSource::pads));
  BOOST_TEST(s.host.sensors.encoder_bits == 10);
  BOOST_TEST((s.sim.integrator == sim::IntegratorKind::rk_merson));
  BOOST_TEST(s.host.law.gains.K_P.size() == 14);
}

BOOST_AUTO_TEST_CASE(the_ideal_tier_keeps_mode_limits_and_no_sensors) {
  RunSpec spec;
  spec.torque_limits = true;
  spec.torque_scale = 0.5;  // the realistic tier's only
  spec.sensors.encoder_bits = 10;
  verify::RunSetup s = verify::runSetup(spec, 14);
  BOOST_TEST((s.host.mode == host::Mode::continuous));
  BOOST_TEST(s.host.torque_limits);
  BOOST_TEST(s.host.torque_scale == 1.0);
  BOOST_TEST(!s.host.sensing);
  BOOST_TEST(s.host.sensors.encoder_bits == control::SensorParams{}.encoder_bits);
  BOOST_TEST((s.sim.integrator == sim::IntegratorKind::cpodes));
  spec.mode = host::Mode::sampled;
  BOOST_TEST((verify::runSetup(spec, 14).sim.integrator == sim::IntegratorKind::rk_merson));
  spec.integrator = sim::IntegratorKind::rk3;
  BOOST_TEST((verify::runSetup(spec, 14).sim.integrator == sim::IntegratorKind::rk3));
}

BOOST_AUTO_TEST_CASE(the_integrators_table_agrees_with_its_functions) {
  for (const std::string& name : enumNameList<sim::IntegratorKind>()) {
    const sim::IntegratorKind k = enumParse<sim::IntegratorKind>(name);
    BOOST_TEST(sim::toString(k) == name);
    BOOST_TEST((sim::parseIntegrator(name) == k));
  }
  BOOST_TEST(enumNameList<sim::IntegratorKind>().size() == 6u);
  // Each is error-controlled, steps at the fixed step, or is rk-merson-fixed: one of the three.
  for (const std::string& name : enumNameList<sim::IntegratorKind>()) {
    const sim::IntegratorKind k = sim::parseIntegrator(name);
    const int kinds = int(sim::isErrorControlled(k)) + int(sim::takesFixedStep(k)) +
                      int(k == sim::IntegratorKind::rk_merson_fixed);
    BOOST_TEST(kinds == 1, name);
  }
}

// The fixed step reaches the integrator's options, and --fast's preset sets it with the rest.
BOOST_AUTO_TEST_CASE(the_fixed_step_and_the_fast_preset_reach_the_run) {
  verify::RunSpec spec;
  spec.integrator = sim::IntegratorKind::semi_explicit_euler;
  spec.fixed_step = 1e-4;
  BOOST_TEST(verify::runSetup(spec, 14).sim.fixed_step == 1e-4);
  verify::applyFast(spec);
  const verify::RunSetup fast = verify::runSetup(spec, 14);
  BOOST_TEST((fast.host.mode == host::Mode::sampled));
  BOOST_TEST(fast.host.rate_hz == verify::kFast.rate_hz);
  BOOST_TEST((fast.sim.integrator == verify::kFast.integrator));
  BOOST_TEST(fast.sim.fixed_step == verify::kFast.fixed_step);
  BOOST_TEST(fast.sim.accuracy == verify::kFast.accuracy);
  // Its step ends on the samples: a whole number of steps per control period.
  const double per_sample = 1 / (verify::kFast.rate_hz * verify::kFast.fixed_step);
  BOOST_TEST(std::abs(per_sample - std::round(per_sample)) < 1e-9);
}

BOOST_AUTO_TEST_CASE(enum_names_parse_and_refuse_naming_field_and_value) {
  BOOST_TEST(std::string(toString(Tier::realistic)) == "realistic");
  BOOST_TEST((verify::parseTier("ideal") == Tier::ideal));
  BOOST_TEST(enumChoices<control::PssForm>() == "paper, min-norm or regularized");
  const auto message = [](auto parse, const std::string& s) -> std::string {
    try {
      parse(s);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  BOOST_TEST(message(verify::parseTier, "real") == "tier 'real': expected ideal or realistic");
  BOOST_TEST(message(host::parseMode, "x") == "mode 'x': expected continuous or sampled");
  BOOST_TEST(message(control::parseGafSource, "y") ==
             "GAF source 'y': expected exact, pads or encoder");
  BOOST_TEST(message(sim::parseIntegrator, "euler") ==
             "integrator 'euler': expected cpodes, rk-merson, rk3, semi-explicit-euler2, "
             "rk-merson-fixed or semi-explicit-euler");
  BOOST_TEST(message(control::parsePssForm, "z") ==
             "PSS form 'z': expected paper, min-norm or regularized");
  BOOST_TEST(std::string(enumToString(static_cast<host::Mode>(7))) == "?");
}
