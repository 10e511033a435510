// The held damper's per-sample rate map (verification/oracle/held_damping.hpp) against an
// independent computation of the same matrix, its identities, and the bound the default
// gains of a general robot use in a sampled loop (docs/theory.md section 4.4).
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <walker/model/morphology.hpp>
#include <walker/model/simbody/walker_model.hpp>
#include <walker/verification/oracle/held_damping.hpp>
#include <walker/verification/simulation/controller_file.hpp>

#include "support/minipup.hpp"
#include "support/run_walker.hpp"

using namespace walker;
namespace fs = std::filesystem;

namespace {

using test::minipup;
using test::minipupPosture;

/// T λ_max(S M⁻¹ Sᵀ K_D) from Simbody's dense M, inverted by Eigen: the other route to
/// the free-base radius (heldDampingRadius multiplies by M⁻¹ in O(n), never forming M).
double radiusFromDenseM(const model::Morphology& m, const Eigen::VectorXd& K_D, double T) {
  model::WalkerModel w(m);
  w.finalize();
  SimTK::State s = w.standingState();
  w.system().realize(s, SimTK::Stage::Position);
  SimTK::Matrix Ms;
  w.matter().calcM(s, Ms);
  const int nu = s.getNU(), n = w.jointCount();
  Eigen::MatrixXd M(nu, nu);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nu; ++j) M(i, j) = Ms(i, j);
  const Eigen::MatrixXd Minv = M.inverse();
  Eigen::MatrixXd AK(n, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      AK(i, k) = Minv(int(w.joints()[i].u), int(w.joints()[k].u)) * K_D[k];
  return T * AK.eigenvalues().real().maxCoeff();
}

}  // namespace

BOOST_AUTO_TEST_CASE(free_base_radius_matches_the_dense_mass_matrix) {
  const model::Morphology m = minipup();
  Eigen::VectorXd kd = verify::gainRule(m).K_D;
  for (int k = 0; k < kd.size(); ++k) kd[k] *= 1 + 0.1 * k;  // unequal joints
  const double r = verify::heldDampingRadius(m, kd, 1e-3);
  BOOST_TEST(r == radiusFromDenseM(m, kd, 1e-3), boost::test_tools::tolerance(1e-9));
  // Linear in K_D and in T.
  BOOST_TEST(verify::heldDampingRadius(m, 3 * kd, 1e-3) == 3 * r, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(verify::heldDampingRadius(m, kd, 2.5e-4) == r / 4, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(held_feet_make_the_joints_less_mobile) {
  // The held feet's mobility is M⁻¹ minus a positive semi-definite term, so every
  // eigenvalue falls: the pinned radius is at most the free one, and here about half.
  const model::Morphology m = minipup();
  const Eigen::VectorXd kd = verify::gainRule(m).K_D;
  const double free = verify::heldDampingRadius(m, kd, 1e-3),
               pinned = verify::heldDampingRadius(m, kd, 1e-3, true);
  BOOST_TEST_MESSAGE("minipup, the rule's K_D at 1 kHz: T lambda_max " << free << " free, "
                                                                       << pinned << " feet held");
  BOOST_TEST(pinned < free);
  BOOST_TEST(pinned > 0.25 * free);
}

BOOST_AUTO_TEST_CASE(bad_input_is_refused) {
  const model::Morphology m = minipup();
  const Eigen::VectorXd kd = verify::gainRule(m).K_D;
  BOOST_CHECK_THROW(verify::heldDampingRadius(m, kd, 0), std::invalid_argument);
  BOOST_CHECK_THROW(verify::heldDampingRadius(m, kd.head(3), 1e-3), std::invalid_argument);
  BOOST_CHECK_THROW(verify::heldDampingRadius(m, -kd, 1e-3), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(default_gains_fit_the_control_loop) {
  const model::Morphology m = minipup();
  const verify::GainRule g = verify::gainRule(m);
  const verify::ControllerFile continuous = verify::defaultController(m),
                               at4k = verify::defaultController(m, 2.5e-4),
                               at1k = verify::defaultController(m, 1e-3);
  BOOST_TEST(continuous.kd_scale == 1.0);
  BOOST_TEST(at4k.kd_scale == 1.0);  // 0.54 at 4 kHz: within the bound
  const double radius = verify::heldDampingRadius(m, g.K_D, 1e-3, true);
  BOOST_TEST(at1k.kd_scale == verify::kHeldDampingBound / radius, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(at1k.gains.K_P[0] == continuous.gains.K_P[0]);  // K_P is the sag's, not the loop's
  for (int k = 0; k < m.jointCount(); ++k)
    BOOST_TEST(at1k.gains.K_D[k] == at1k.kd_scale * g.K_D[k], boost::test_tools::tolerance(5e-3));
  // The walker keeps the paper's gains at every rate.
  const model::Morphology walker = model::preset("arachnid");
  BOOST_TEST(verify::defaultController(walker, 1e-3).gains.K_D[0] == 0.05);
  BOOST_TEST(verify::defaultController(walker, 1e-3).kd_scale == 1.0);
}

// The decisive pair at 1 kHz: minipup under (22) collapses with the rule's K_D (the held
// damper's radius 2.2 with the feet held) and stands with the defaults fitted to the loop.
BOOST_AUTO_TEST_CASE(minipup_stands_at_1kHz_on_its_fitted_defaults_and_falls_without_the_bound) {
  const fs::path dir = fs::temp_directory_path() / ("walker_test_held_damping_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto imported = test::runWalkerIn(
      dir, {"model", "import-urdf", std::string(WALKER_SOURCE_DIR) + "/tests/data/minipup.urdf",
            "--feet", "FL_foot,FR_foot,RR_foot,RL_foot", "--posture", minipupPosture(), "--out", "pup.json"},
      30);
  BOOST_TEST_REQUIRE(imported.status == 0, imported.output);
  const std::vector<std::string> run{"simulate", "--morphology", "pup.json", "--law", "eq22",
                                     "--duration", "0.5", "--mode", "sampled", "--rate", "1000"};
  const auto fitted = test::runWalkerIn(dir, run, 120);
  BOOST_TEST(fitted.status == 0, fitted.output);
  BOOST_TEST(fitted.output.find("K_D x 0.46 for the 1000 Hz loop") != std::string::npos, fitted.output);

  const verify::GainRule g = verify::gainRule(minipup());
  std::ofstream(dir / "rule.json") << "{\"gains\": {\"K_P\": " << g.K_P << ", \"K_D\": [" << [&] {
    std::string s;
    for (int k = 0; k < g.K_D.size(); ++k) s += (k ? ", " : "") + std::to_string(g.K_D[k]);
    return s;
  }() << "]}}";
  std::vector<std::string> unbounded = run;
  unbounded.insert(unbounded.end(), {"--controller", "rule.json"});
  const auto fell = test::runWalkerIn(dir, unbounded, 120);
  BOOST_TEST(fell.status == 1, fell.output);
  BOOST_TEST(fell.output.find("implausible") != std::string::npos, fell.output);
  std::error_code ec;
  fs::remove_all(dir, ec);
}
