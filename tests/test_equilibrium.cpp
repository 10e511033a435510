// verification/equilibrium: the closed loop's static equilibrium.  Checked against what
// defines an equilibrium (the robot, started there at rest, does not move), and against
// the laws' static balance derived by hand (docs/theory.md section 8.1): a law that cancels
// the contact loads in its joints ((8), (27)) stands at its set point, one that does not
// ((22)) holds K_P e = G_j - h_j, and on the fixed base (2) holds K_P e = 0 exactly.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include <walker/model/morphology.hpp>
#include <walker/verification/simulation/equilibrium.hpp>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;

namespace {

verify::RunSpec spec(control::LawId law, model::Mechanics m = model::Mechanics::compliant) {
  verify::RunSpec s;
  s.law = law;
  s.mechanics = m;
  s.duration = 0.3;
  s.accuracy = 1e-9;
  return s;
}

/// A run from the equilibrium of `s`, with every measurement field.
struct Run {
  sim::Simulation sim;
  verify::EquilibriumResult eq;
  Run(const verify::RunSpec& s, const std::vector<double>& offsets = {})
      : sim(model::preset("arachnid"), options(s), verify::runSetup(s, 14).sim, s.mechanics) {
    eq = verify::equilibriumStart(model::preset("arachnid"), s, offsets, sim.initialState());
  }
  static host::HostOptions options(const verify::RunSpec& s) {
    host::HostOptions o = verify::runSetup(s, 14).host;
    o.measure_everything = true;
    return o;
  }
};

double maxKineticEnergy(sim::Simulation& sim) {
  double ke = 0;
  const sim::RunResult r = sim.run([&](const sim::Sample& x) { ke = std::max(ke, x.kinetic_energy); });
  BOOST_TEST_REQUIRE(r.finished, r.stop_reason);
  return ke;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_robot_started_at_its_equilibrium_does_not_move) {
  for (control::LawId law : {control::LawId::pd, control::LawId::eq22, control::LawId::eq27}) {
    Run r(spec(law));
    BOOST_TEST_INFO("law " << control::toString(law));
    BOOST_TEST(r.eq.converged, r.eq.message);
    BOOST_TEST(r.eq.feet_loaded == 4);
    BOOST_TEST(r.eq.min_foot_load > 2.0);  // m g / 4 = 2.94 N, shared unevenly
    // From the pressed standing pose, the same robot moves: KE ~1e-4 J within 0.3 s.
    BOOST_TEST(maxKineticEnergy(r.sim) < 1e-14);
  }
}

BOOST_AUTO_TEST_CASE(the_static_balance_of_each_law_as_derived) {
  // At rest: τ_j = -(gravity + contact)_j = G_j - h_j.  (8): τ = K_P e + G_j - h_j, so e = 0;
  // (27): τ = K_P e + J_cᵀf_g with J_cᵀf_g = G_j - h_j once the feet carry m g, so e = 0;
  // (22): τ = K_P e, so K_P e = G_j - h_j, a sag.
  for (control::LawId law : {control::LawId::eq8, control::LawId::eq27, control::LawId::eq22}) {
    Run r(spec(law));
    BOOST_TEST_INFO("law " << control::toString(law));
    SimTK::State s = r.sim.initialState();
    r.sim.host().initialize(s);
    const control::Measurement& m = r.sim.host().measurement(s);
    const Eigen::VectorXd e = m.q_des - m.q;
    const Eigen::VectorXd load = m.G_j - m.h_j;
    BOOST_TEST(load.cwiseAbs().maxCoeff() > 0.01);  // the legs do carry load
    if (law == control::LawId::eq22)
      BOOST_TEST((2.0 * e - load).cwiseAbs().maxCoeff() < 1e-8 * load.cwiseAbs().maxCoeff());
    else
      BOOST_TEST(e.cwiseAbs().maxCoeff() < 1e-9);
  }
}

BOOST_AUTO_TEST_CASE(on_the_fixed_base_a_gravity_compensated_law_stands_at_its_set_point) {
  Run r(spec(control::LawId::eq2, model::Mechanics::fixed_base));
  BOOST_TEST(r.eq.converged, r.eq.message);
  BOOST_TEST(r.eq.feet_loaded == 0);  // no ground
  SimTK::State s = r.sim.initialState();
  r.sim.host().initialize(s);
  const control::Measurement& m = r.sim.host().measurement(s);
  BOOST_TEST((m.q_des - m.q).cwiseAbs().maxCoeff() < 1e-10);
  // The model-free (22) has no G_j: its legs sag until K_P e = G_j.
  Run sag(spec(control::LawId::eq22, model::Mechanics::fixed_base));
  SimTK::State t = sag.sim.initialState();
  sag.sim.host().initialize(t);
  const control::Measurement& n = sag.sim.host().measurement(t);
  BOOST_TEST((2.0 * (n.q_des - n.q) - n.G_j).cwiseAbs().maxCoeff() < 1e-8);
  BOOST_TEST(maxKineticEnergy(sag.sim) < 1e-14);
}

BOOST_AUTO_TEST_CASE(joint_offsets_are_reseated_with_every_foot_loaded) {
  std::vector<double> offsets(14);
  for (int k = 0; k < 14; ++k) offsets[k] = 0.01 * std::sin(1.7 * k + 0.3);
  Run r(spec(control::LawId::eq22), offsets);
  BOOST_TEST(r.eq.converged, r.eq.message);
  BOOST_TEST(r.eq.feet_loaded == 4);
  Run at(spec(control::LawId::eq22));
  const auto& joints = r.sim.model().joints();
  for (int k = 0; k < 14; ++k)
    BOOST_TEST(r.sim.initialState().getQ()[joints[k].q] -
                   at.sim.initialState().getQ()[joints[k].q] ==
               offsets[k], boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(a_rotation_locked_base_keeps_its_orientation) {
  Run r(spec(control::LawId::eq27, model::Mechanics::rotation_locked));
  BOOST_TEST(r.eq.converged, r.eq.message);
  BOOST_TEST(r.eq.feet_loaded == 4);
  const SimTK::State& s = r.sim.initialState();
  r.sim.model().system().realize(s, SimTK::Stage::Position);
  const SimTK::Rotation& R = r.sim.model().base().getBodyRotation(s);
  BOOST_TEST(std::abs(R[0][0] - 1) + std::abs(R[1][1] - 1) + std::abs(R[2][2] - 1) < 1e-12);
}
