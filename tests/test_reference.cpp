// Tests of verification/oracle/reference.cpp, the replay's reference: the dense measurement
// agrees with the host's O(n) one, every law written from its equation agrees with
// controller/laws.cpp, and the replay recorded in each sample is near zero for the host as
// built, in both modes, and large for a host that does not apply the law.
#include <boost/test/unit_test.hpp>

#include <random>

#include <walker/verification/oracle/reference.hpp>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;

namespace {

host::HostOptions options(control::LawId id, host::Mode mode) {
  host::HostOptions ho;
  ho.law.id = id;
  ho.law.gains = control::Gains::defaults(14);
  if (id == control::LawId::eq36) ho.law.pss.budget = 1.5;
  ho.mode = mode;
  ho.rate_hz = 1000;
  return ho;
}

/// Runs 0.1 s from a perturbed stance and returns the samples.
std::vector<sim::Sample> run(host::HostOptions ho, std::uint64_t seed) {
  sim::SimOptions so;
  so.duration = 0.1;
  so.integrator = ho.mode == host::Mode::sampled ? sim::IntegratorKind::rk_merson
                                                 : sim::IntegratorKind::cpodes;
  sim::Simulation simulation(model::preset("arachnid"), ho, so);
  model::WalkerModel& m = simulation.model();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> q = m.posture();
  for (double& x : q) x += 0.03 * u(rng);
  SimTK::State& s = simulation.initialState();
  m.setPose(s, q, 0, 0, 0, 0, m.staticPenetration());
  for (const auto& j : m.joints()) s.updU()[j.u] = 0.5 * u(rng);
  std::vector<sim::Sample> out;
  const sim::RunResult r = simulation.run([&](const sim::Sample& x) { out.push_back(x); });
  BOOST_TEST_REQUIRE(r.finished, r.stop_reason);
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(replay_of_every_law_is_rounding_small_in_both_modes) {
  for (host::Mode mode : {host::Mode::continuous, host::Mode::sampled}) {
    for (control::LawId id : control::allLaws()) {
      const auto samples = run(options(id, mode), 3);
      int replayed = 0;
      for (const sim::Sample& s : samples) {
        BOOST_TEST_INFO(control::toString(id) << " " << host::toString(mode) << " t " << s.t);
        BOOST_TEST(s.measure_error <= 1e-9 * std::max(1.0, s.measure_scale));
        if (!s.replayed) continue;
        ++replayed;
        BOOST_TEST(s.replay_error <= 1e-9 * s.replay_scale);
        BOOST_TEST(s.replay_applied_error <= 1e-9 * s.replay_scale);
      }
      // Every output sample is a control sample at 1 kHz: all of them are replayed.
      BOOST_TEST(replayed == static_cast<int>(samples.size()),
                 control::toString(id) << " " << host::toString(mode) << ": " << replayed
                                       << " of " << samples.size() << " replayed");
    }
  }
}

BOOST_AUTO_TEST_CASE(replay_sees_a_host_that_never_writes_the_held_torque) {
  host::HostOptions ho = options(control::LawId::eq22, host::Mode::sampled);
  ho.hold_override = [](Eigen::VectorXd& tau) { tau.setZero(); };
  const auto samples = run(ho, 4);
  double worst = 0;
  for (const sim::Sample& s : samples)
    if (s.replayed) worst = std::max(worst, s.replay_error / s.replay_scale);
  BOOST_TEST(worst > 1e-3);
}

BOOST_AUTO_TEST_CASE(measurement_difference_sees_a_wrong_field) {
  // The dense measurement against itself is exact; a wrong h_j is seen only by a law that
  // reads h (its declared inputs), a wrong v_c by every law.
  host::HostOptions ho = options(control::LawId::eq10, host::Mode::continuous);
  sim::SimOptions so;
  so.duration = 0.01;
  sim::Simulation simulation(model::preset("arachnid"), ho, so);
  const SimTK::State& s = simulation.initialState();
  simulation.model().system().realize(s, SimTK::Stage::Velocity);
  verify::DenseScratch scratch;
  control::Measurement dense(14, 4);
  verify::denseMeasurement(simulation.model().legged(), nullptr, s, dense, scratch);
  BOOST_TEST(verify::measurementDifference(dense, dense, {true, true, true}).max_abs == 0);
  control::Measurement wrong = dense;
  wrong.h_j[3] += 0.01;
  BOOST_TEST(verify::measurementDifference(wrong, dense, {false, true, false}).max_abs == 0.01,
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(verify::measurementDifference(wrong, dense, {false, false, true}).max_abs == 0);
  wrong = dense;
  wrong.v_c.z() += 1e-3;
  BOOST_TEST(verify::measurementDifference(wrong, dense, {}).max_abs > 0);
  // And the host's own O(n) measurement matches the dense one.
  const control::Measurement& host = simulation.host().measurement(s);
  const auto d = verify::measurementDifference(host, dense, control::lawInfo(control::LawId::eq10).inputs);
  BOOST_TEST(d.max_abs <= 1e-12 * std::max(1.0, d.scale));
}
