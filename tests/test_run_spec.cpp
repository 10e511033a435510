// Tests of verification/run_spec.cpp: the one builder of a run's host and integrator
// options, and that the suite's jobs get the options they got before it existed.
#define BOOST_TEST_MODULE run_spec
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

#include <walker/verification/run_spec.hpp>
#include <walker/verification/runner.hpp>

using namespace walker;
using verify::RunSpec;
using verify::Tier;

namespace {

// The runner's options of a job as it built them before RunSpec (verification/runner.cpp
// at 6a74ac3), kept here as the reference the builder must reproduce.
struct Before {
  host::HostOptions host;
  sim::SimOptions sim;
};

Before before(const verify::Suite& suite, const model::Morphology& m, const verify::Job& job,
              verify::SplitMix64& rng) {
  Before b;
  sim::SimOptions& so = b.sim;
  so.duration = job.config.duration;
  so.output_interval = job.config.output_interval;
  so.integrator = job.config.integrator;
  so.accuracy = job.config.accuracy;
  so.max_steps = suite.max_steps;
  so.max_wall_seconds = suite.max_wall_seconds;
  const int n = m.jointCount();
  host::HostOptions& ho = b.host;
  ho.law.id = job.law;
  ho.law.gains = control::Gains::defaults(n);
  ho.law.pss.form = job.config.pss;
  ho.law.pss.eps = job.config.eps;
  ho.law.pss.budget =
      job.law == control::LawId::eq36 ? job.config.law36_budget : job.config.pss_budget;
  ho.mode = job.config.mode;
  ho.rate_hz = job.config.rate_hz;
  if (job.config.tier == Tier::realistic) {
    ho.sensing = true;
    ho.sensors.gaf = job.config.gaf;
    ho.torque_limits = true;
    ho.torque_scale = job.config.torque_scale;
  }
  if (control::lawInfo(job.law).tracking) {
    Eigen::VectorXd q0(n), a(n), f(n), phi(n);
    for (int k = 0; k < n; ++k) {
      q0[k] = m.posture[k];
      a[k] = suite.track_amplitude;
      f[k] = rng.uniform(suite.track_freq_min, suite.track_freq_max);
      phi[k] = rng.uniform(0, 2 * kPi);
    }
    ho.reference = std::make_shared<control::Sinusoids>(q0, a, f, phi);
  }
  return b;
}

bool sameGains(const control::Gains& a, const control::Gains& b) {
  return a.K_P == b.K_P && a.K_D == b.K_D && a.K_j == b.K_j && a.K_F == b.K_F && a.K_c == b.K_c;
}

bool sameSensors(const control::SensorParams& a, const control::SensorParams& b) {
  return a.encoders == b.encoders && a.encoder_bits == b.encoder_bits &&
         a.velocity_cutoff_hz == b.velocity_cutoff_hz && a.gaf == b.gaf &&
         a.pad_resolution == b.pad_resolution && a.accel_cutoff_hz == b.accel_cutoff_hz &&
         a.stance_band == b.stance_band;
}

// Two references are the same when both are the posture or both give the same q_d, q̇_d.
bool sameReference(const control::Reference* a, const control::Reference* b, int n) {
  if (!a || !b) return a == b;
  if (a->jointCount() != n || b->jointCount() != n) return false;
  Eigen::VectorXd qa(n), va(n), qb(n), vb(n);
  for (double t : {0.0, 0.37, 1.9, 7.3}) {
    a->evaluate(t, qa, va);
    b->evaluate(t, qb, vb);
    if (qa != qb || va != vb) return false;
  }
  return true;
}

void compareSuite(const std::string& name) {
  const verify::Suite suite = verify::loadSuite(name);
  const model::Morphology m = model::loadMorphology(suite.morphology);
  const int n = m.jointCount();
  const std::vector<verify::Job> jobs = verify::planJobs(suite);
  BOOST_TEST_REQUIRE(!jobs.empty());
  for (const verify::Job& job : jobs) {
    BOOST_TEST_CONTEXT("suite " << name << " job " << job.index) {
      verify::SplitMix64 rng_old(job.seed), rng_new(job.seed);
      const auto& family = *std::find_if(suite.families.begin(), suite.families.end(),
                                         [&](const auto& f) { return f.name == job.family; });
      verify::drawInitialState(family, m, rng_old);
      verify::drawInitialState(family, m, rng_new);
      const Before o = before(suite, m, job, rng_old);
      const verify::RunSetup s = verify::runSetup(verify::jobSpec(suite, m, job, rng_new), n);
      BOOST_TEST((s.host.law.id == o.host.law.id));
      BOOST_TEST(sameGains(s.host.law.gains, o.host.law.gains));
      BOOST_TEST((s.host.law.pss.form == o.host.law.pss.form));
      BOOST_TEST(s.host.law.pss.eps == o.host.law.pss.eps);
      BOOST_TEST(s.host.law.pss.budget == o.host.law.pss.budget);
      BOOST_TEST(s.host.law.law36.kappa_min == o.host.law.law36.kappa_min);
      BOOST_TEST(s.host.law.law36.kappa_rate_max == o.host.law.law36.kappa_rate_max);
      BOOST_TEST(s.host.law.law36.kappa_rise_max == o.host.law.law36.kappa_rise_max);
      BOOST_TEST(sameReference(s.host.reference.get(), o.host.reference.get(), n));
      BOOST_TEST((s.host.mode == o.host.mode));
      BOOST_TEST(s.host.rate_hz == o.host.rate_hz);
      BOOST_TEST(s.host.torque_limits == o.host.torque_limits);
      BOOST_TEST(s.host.torque_scale == o.host.torque_scale);
      BOOST_TEST(s.host.sensing == o.host.sensing);
      BOOST_TEST(sameSensors(s.host.sensors, o.host.sensors));
      BOOST_TEST(s.host.measure_everything == o.host.measure_everything);
      BOOST_TEST(s.sim.duration == o.sim.duration);
      BOOST_TEST(s.sim.output_interval == o.sim.output_interval);
      BOOST_TEST(s.sim.accuracy == o.sim.accuracy);
      BOOST_TEST((s.sim.integrator == o.sim.integrator));
      BOOST_TEST(s.sim.fixed_step == o.sim.fixed_step);
      BOOST_TEST(s.sim.max_steps == o.sim.max_steps);
      BOOST_TEST(s.sim.max_wall_seconds == o.sim.max_wall_seconds);
      BOOST_TEST(s.sim.replay == o.sim.replay);
      // The generators are where they were: the trial draws nothing more or less.
      BOOST_TEST(rng_new.next() == rng_old.next());
    }
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_ci_suites_jobs_get_the_options_they_had) { compareSuite("ci"); }

BOOST_AUTO_TEST_CASE(the_realistic_suites_jobs_get_the_options_they_had) {
  compareSuite("realistic");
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
  BOOST_TEST(enumNameList<sim::IntegratorKind>().size() == 5u);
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
             "integrator 'euler': expected cpodes, rk-merson, rk3, semi-explicit-euler2 or "
             "rk-merson-fixed");
  BOOST_TEST(message(control::parsePssForm, "z") ==
             "PSS form 'z': expected paper, min-norm or regularized");
  BOOST_TEST(std::string(enumToString(static_cast<host::Mode>(7))) == "?");
}
