// model::Mechanics::rigid_feet and the host on it (docs/theory.md sections 8.2, 8.4, 8.6):
// the Balls hold the feet's centres, their reactions carry the robot, the ledger closes
// with them (an ideal constraint at a fixed point does no work), (2) holds (7) to c ε T,
// the host's reactions equal the ones read through another Simbody route, and a law that
// feeds the contact forces back is refused in continuous mode.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include <walker/model/morphology.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/oracle/reference.hpp>
#include <walker/verification/simulation/equilibrium.hpp>
#include <walker/verification/simulation/run_spec.hpp>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;

namespace {

verify::RunSpec spec(control::LawId law, host::Mode mode, double eps) {
  verify::RunSpec s;
  s.law = law;
  s.mechanics = model::Mechanics::rigid_feet;
  s.mode = mode;
  s.eps = eps;
  s.duration = 0.2;
  s.accuracy = 1e-8;
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_rigid_feet_run_of_law_2_closes_its_ledger_and_holds_7) {
  const model::Morphology morph = model::preset("arachnid");
  const verify::RunSpec s = spec(control::LawId::eq2, host::Mode::continuous, 1e-4);
  const verify::RunSetup setup = verify::runSetup(s, morph.jointCount());
  sim::Simulation sim(morph, setup.host, setup.sim, setup.mechanics);
  // Joint rates that the constraints must first make consistent (projected at the start).
  SimTK::State& x = sim.initialState();
  for (const auto& j : sim.model().joints()) x.updU()[j.u] = 0.1 * std::sin(double(j.u));
  std::vector<sim::Sample> samples;
  const sim::RunResult r = sim.run([&](const sim::Sample& z) { samples.push_back(z); });
  BOOST_TEST_REQUIRE(r.finished, r.stop_reason);
  const sim::Sample& a = samples.front();
  const sim::Sample& b = samples.back();
  BOOST_TEST(a.feet_in_contact == 4);
  // The held centres do not move: their reaction does no work (W_c to the constraint
  // tolerance), and the physics balance closes with it.
  for (std::size_t i = 0; i < a.foot_centre.size(); ++i)
    BOOST_TEST(std::abs(b.foot_centre[i] - a.foot_centre[i]) < 1e-9);
  BOOST_TEST(std::abs(b.ledger.W_c) < 1e-9);
  BOOST_TEST(a.kinetic_energy > 1e-6);  // the projected rates did move the robot
  double physics = 0, closure = 0;
  for (const sim::Sample& z : samples) {
    physics = std::max(physics, std::abs(z.physicsEnergy() - a.physicsEnergy()));
    // (2): ΔQ + D_j - W_c - Π = 0 (docs/theory.md section 4.1).
    const double c = (z.storage() - a.storage()) + (z.ledger.D_j - a.ledger.D_j) -
                     (z.ledger.W_c - a.ledger.W_c) - (z.ledger.Pi - a.ledger.Pi);
    closure = std::max(closure, std::abs(c));
  }
  BOOST_TEST(physics < 1e-7);  // the check's tolerance at accuracy 1e-8: 10 · 1e-8 · 1 J
  BOOST_TEST(closure < 1e-7);
  // (7), literally: ΔQ ≤ W_c, the deficit ∫max(0, Q̇ - P_c) at most c ε T (section 8.4:
  // c ≈ m g ℓ = 1.2 W s/rad on the arachnid, T = 0.2 s): 2.4e-5 J; and it is all Π_eps's.
  BOOST_TEST(b.ledger.Q_excess < 1.2 * 1e-4 * 0.2);
  BOOST_TEST(b.ledger.Q_excess <= b.ledger.Pi_eps + 1e-9);
}

BOOST_AUTO_TEST_CASE(the_host_reads_the_reactions_that_simbody_books_on_the_constraints) {
  // The measurement check against the dense one, whose forces come from
  // Constraint::getConstraintForcesAsVectors, not from the Ball's reaction accessor.
  const model::Morphology morph = model::preset("arachnid");
  verify::RunSpec s = spec(control::LawId::eq22, host::Mode::continuous, 1e-2);
  verify::RunSetup setup = verify::runSetup(s, morph.jointCount());
  setup.host.measure_everything = true;
  sim::Simulation sim(morph, setup.host, setup.sim, setup.mechanics);
  SimTK::State x = sim.initialState();
  for (const auto& j : sim.model().joints()) x.updU()[j.u] = 0.3 * std::cos(double(j.u));
  sim.model().applyMechanics(x);
  sim.host().initialize(x);
  sim.model().system().realize(x, SimTK::Stage::Acceleration);
  control::Measurement dense(morph.jointCount(), 4);
  verify::DenseScratch w;
  verify::denseMeasurement(sim.host().system(), nullptr, x, dense, w);
  const verify::Difference d =
      verify::measurementDifference(sim.host().measurement(x), dense, control::Inputs{true, true, true});
  BOOST_TEST(d.max_abs < 1e-9 * std::max(1.0, d.scale));
  // Newton for the whole robot: the reactions are the only force on it but gravity, so
  // Σ F_i = m (a_c + g e_z), with a_c from Simbody's accelerations.
  const SimTK::Vec3 a_c = sim.model().matter().calcSystemMassCenterAccelerationInGround(x);
  const double m = sim.model().totalMass();
  for (int k = 0; k < 3; ++k)
    BOOST_TEST(std::abs(dense.foot_force.row(k).sum() - m * (a_c[k] + (k == 2 ? model::kGravity : 0))) <
               1e-9 * m * model::kGravity);
}

BOOST_AUTO_TEST_CASE(a_contact_feedback_law_is_refused_in_continuous_mode_and_runs_sampled) {
  const model::Morphology morph = model::preset("arachnid");
  for (control::LawId law : {control::LawId::eq8, control::LawId::eq10, control::LawId::eq15,
                             control::LawId::eq25, control::LawId::eq27, control::LawId::eq36}) {
    BOOST_TEST_INFO("law " << control::toString(law));
    BOOST_TEST(host::feedsContactForces(law));
    verify::RunSpec s = spec(law, host::Mode::continuous, 1e-2);
    if (law == control::LawId::eq36) s.pss_budget = 1.5;  // (36) needs its budget
    const verify::RunSetup setup = verify::runSetup(s, morph.jointCount());
    try {
      sim::Simulation sim(morph, setup.host, setup.sim, setup.mechanics);
      BOOST_ERROR("not refused");
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      BOOST_TEST(m.find(std::string("law '") + control::toString(law) +
                        "' in continuous mode on rigid feet") != std::string::npos, m);
      BOOST_TEST(m.find("--mode sampled") != std::string::npos, m);
    }
  }
  for (control::LawId law : {control::LawId::pd, control::LawId::eq2, control::LawId::eq12,
                             control::LawId::eq22})
    BOOST_TEST(!host::feedsContactForces(law));
  // Sampled, (8) starts from the set point at rest with the least-norm static reactions,
  // an exact rest of the delayed loop (docs/theory.md section 8.6).
  verify::RunSpec s = spec(control::LawId::eq8, host::Mode::sampled, 1e-2);
  SimTK::State x;
  {
    const verify::RunSetup setup = verify::runSetup(s, morph.jointCount());
    sim::Simulation sim(morph, setup.host, setup.sim, setup.mechanics);
    x = sim.initialState();
    const verify::EquilibriumResult eq = verify::rigidFeetEquilibrium(morph, s, x);
    BOOST_TEST(eq.converged, eq.message);
    BOOST_TEST(eq.residual < 1e-12);
  }
}
