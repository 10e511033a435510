// verification/stability and stability_study: the linearized closed loop's eigenvalues.
// Against a system with known eigenvalues (the fixed-base walker under PD with exact
// gravity compensation: M_jj q̈ = -K_P δq - K_D δq̇, whose eigenvalues come from calcM,
// independently of the finite differences), and against the motion itself (a displaced
// equilibrium grows or decays at the predicted rate).
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include <walker/model/morphology.hpp>
#include <walker/verification/simulation/simulation.hpp>
#include <walker/verification/suite/stability_study.hpp>

using namespace walker;

namespace {

verify::RunSpec spec(control::LawId law, model::Mechanics m = model::Mechanics::compliant) {
  verify::RunSpec s;
  s.law = law;
  s.mechanics = m;
  return s;
}

std::vector<double> sortedRealParts(const Eigen::VectorXcd& v) {
  std::vector<double> r;
  for (int i = 0; i < v.size(); ++i) r.push_back(v[i].real());
  std::sort(r.begin(), r.end());
  return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(fixed_base_pd_has_the_eigenvalues_of_its_mass_matrix_and_gains) {
  const model::Morphology morph = model::preset("arachnid");
  verify::RunSpec s = spec(control::LawId::pd, model::Mechanics::fixed_base);
  control::Gains g = control::Gains::defaults(14);
  for (int k = 0; k < 14; ++k) {  // distinct gains, so that a mix-up of joints shows
    g.K_P[k] = 1.0 + 0.2 * k;
    g.K_D[k] = 0.02 + 0.003 * k;
  }
  s.gains = g;
  const verify::StabilityPoint p = verify::analyseStability(morph, s);
  BOOST_TEST_REQUIRE(p.equilibrium.converged);
  BOOST_TEST_REQUIRE(bool(p.linear));
  BOOST_TEST(p.linear->coordinates.size() == 14u);  // the locked base is left out
  // The reference: the joint block of calcM at the posture (the equilibrium of PD with
  // gravity compensation on a fixed base), and A = [0 I; -M⁻¹K_P -M⁻¹K_D].
  model::WalkerModel wm(morph, model::Mechanics::fixed_base);
  wm.finalize();
  SimTK::State st = wm.standingState();
  wm.system().realize(st, SimTK::Stage::Position);
  SimTK::Matrix M;
  wm.matter().calcM(st, M);
  Eigen::MatrixXd Mjj(14, 14);
  for (int a = 0; a < 14; ++a)
    for (int b = 0; b < 14; ++b) Mjj(a, b) = M(wm.joints()[a].u, wm.joints()[b].u);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(28, 28);
  A.topRightCorner(14, 14).setIdentity();
  const Eigen::MatrixXd Minv = Mjj.inverse();
  A.bottomLeftCorner(14, 14) = -Minv * g.K_P.asDiagonal();
  A.bottomRightCorner(14, 14) = -Minv * g.K_D.asDiagonal();
  const Eigen::VectorXcd want = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
  Eigen::VectorXcd got(p.linear->modes.size());
  for (std::size_t i = 0; i < p.linear->modes.size(); ++i) got[i] = p.linear->modes[i].eigenvalue;
  BOOST_TEST_REQUIRE(got.size() == want.size());
  const std::vector<double> a = sortedRealParts(got), b = sortedRealParts(want);
  double scale = 0;
  for (double x : b) scale = std::max(scale, std::abs(x));
  for (std::size_t i = 0; i < a.size(); ++i)
    BOOST_TEST(std::abs(a[i] - b[i]) < 1e-6 * scale, "Re " << a[i] << " vs " << b[i]);
  BOOST_TEST(p.linear->verdict() == "stable");
}

BOOST_AUTO_TEST_CASE(the_sign_of_the_largest_real_part_flips_with_the_joint_damping) {
  // (27) on compliant feet at the default gains, then with K_D = 0.5 (docs/theory.md 8.3).
  const model::Morphology morph = model::preset("arachnid");
  const verify::StabilityPoint soft = verify::analyseStability(morph, spec(control::LawId::eq27));
  BOOST_TEST_REQUIRE(bool(soft.linear));
  BOOST_TEST(soft.linear->verdict() == "unstable");
  BOOST_TEST(soft.maxGrowth() > 10.0);
  verify::RunSpec damped = spec(control::LawId::eq27);
  control::Gains g = control::Gains::defaults(14);
  g.K_D.setConstant(0.5);
  damped.gains = g;
  const verify::StabilityPoint stiff = verify::analyseStability(morph, damped);
  BOOST_TEST_REQUIRE(bool(stiff.linear));
  BOOST_TEST(stiff.maxGrowth() < -1.0);
  BOOST_TEST(stiff.linear->verdict() != "unstable");
  // The flat ground's symmetries are not coordinates: 37 = 17 positions + 20 speeds.
  BOOST_TEST(stiff.linear->A.rows() == 37);
}

BOOST_AUTO_TEST_CASE(a_displaced_equilibrium_grows_at_the_predicted_rate) {
  const model::Morphology morph = model::preset("arachnid");
  const verify::RunSpec s = spec(control::LawId::eq27);
  const verify::StabilityPoint p = verify::analyseStability(morph, s);
  const verify::GrowthObservation o = verify::observeGrowth(morph, s, p, 0.5);
  BOOST_TEST_REQUIRE(o.error.empty(), o.error);
  BOOST_TEST(o.observed == o.predicted, boost::test_tools::tolerance(0.05));
  BOOST_TEST(o.d_end > 1e3 * o.d_start);
}

BOOST_AUTO_TEST_CASE(a_sampled_host_is_refused) {
  const model::Morphology morph = model::preset("arachnid");
  host::HostOptions ho;
  ho.law.id = control::LawId::pd;
  ho.law.gains = control::Gains::defaults(14);
  ho.mode = host::Mode::sampled;
  sim::Simulation sim(morph, ho, sim::SimOptions{});
  BOOST_CHECK_THROW(verify::linearize(sim.host(), sim.initialState()), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_map_covers_its_grid) {
  const auto kp = verify::logSpaced(0.5, 8, 3), kd = verify::logSpaced(0.02, 0.5, 2);
  BOOST_TEST(kp.front() == 0.5);
  BOOST_TEST(kp.back() == 8.0, boost::test_tools::tolerance(1e-12));
  const auto map = verify::stabilityMap(model::preset("arachnid"), spec(control::LawId::eq27), kp, kd);
  BOOST_TEST(map.size() == 6u);
  for (const verify::MapPoint& m : map) {
    BOOST_TEST(m.equilibrium);
    BOOST_TEST((m.kd < 0.1 ? m.growth > 0 : m.growth < 0), "K_P " << m.kp << " K_D " << m.kd);
  }
}
