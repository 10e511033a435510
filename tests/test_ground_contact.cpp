// Tests of system/ground_contact.cpp: the closed-form sphere-ground contact against Simbody's
// own CompliantContactSubsystem, which it replaces for the walker.  One System holds both: a
// free body carrying an offset sphere that is a ContactSurface of the subsystem (against a
// half-space at z = h) and a GroundSphere of the GroundContact, with the same parameters.
// At random States (resting, pressing, pulling apart faster than the contact pushes; slip
// from zero through stiction and the Stribeck fall to sliding) every contact quantity of the
// two must agree to rounding: the force, its point, the potential energy, the dissipated
// power (both z derivatives), and whether there is a contact at all.  The comparison fails
// for a contact made wrong in any one parameter.  And an integrated drop onto the ground
// closes the books: the mechanical energy lost is the energy the contacts dissipated.  An
// impossible parameter is refused, naming it.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>

#include <walker/system/ground_contact.hpp>

using namespace walker;
using SimTK::Vec3;

namespace {

constexpr double kHeight = 0.1;   // the ground plane [m]
constexpr double kRadius = 0.05;  // the sphere [m]
const Vec3 kCentreB(0.02, -0.01, 0.03);  // the sphere's centre on the body [m]

host::ContactModel model() {
  host::ContactModel m;
  m.stiffness = 1e6;
  m.dissipation = 0.7;
  m.static_friction = 0.9;
  m.dynamic_friction = 0.6;
  m.viscous_friction = 0.05;
  m.transition_velocity = 0.01;
  return m;
}

// Both contacts on one free body.  `ours` is the GroundContact's model (the subsystem's is
// always model()), so that a wrong one can be compared too.
struct Pair {
  explicit Pair(const host::ContactModel& ours = model())
      : matter(system), forces(system), gravity(forces, matter, -SimTK::ZAxis, 9.81),
        tracker(system), contact(system, tracker) {
    const host::ContactModel m = model();
    contact.setTransitionVelocity(m.transition_velocity);
    contact.setTrackDissipatedEnergy(true);
    // Each surface 2^(3/2) k: Simbody puts the two surfaces' k^(2/3) in series.
    const SimTK::ContactMaterial material(m.stiffness * std::pow(2.0, 1.5), m.dissipation,
                                          m.static_friction, m.dynamic_friction,
                                          m.viscous_friction);
    SimTK::Body::Rigid body(SimTK::MassProperties(1.0, Vec3(0), SimTK::UnitInertia(0.01)));
    body.addContactSurface(SimTK::Transform(kCentreB),
                           SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(kRadius), material));
    free = SimTK::MobilizedBody::Free(matter.Ground(), body);
    // The half-space's outward normal is -x of its frame: turn it to +z with an exactly
    // representable rotation (Rotation(Pi/2, YAxis) has 6e-17 entries).
    const SimTK::Rotation R(SimTK::Mat33(0, 0, 1, 0, 1, 0, -1, 0, 0), true);
    matter.Ground().updBody().addContactSurface(
        SimTK::Transform(R, Vec3(0, 0, kHeight)),
        SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), material));
    ground = new host::GroundContact(forces, ours, kHeight,
                                     {{free.getMobilizedBodyIndex(), kCentreB, kRadius}});
    SimTK::Force::Custom(forces, ground);
    state = system.realizeTopology();
  }

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::Force::Gravity gravity;
  SimTK::ContactTrackerSubsystem tracker;
  SimTK::CompliantContactSubsystem contact;
  SimTK::MobilizedBody::Free free;
  host::GroundContact* ground = nullptr;
  SimTK::State state;
};

// A random State: the sphere's lowest point from 0.4 r above the ground to 0.4 r into it,
// any orientation, and speeds from rest to 10 m/s, with a share of exact zeros (no slip).
void randomState(Pair& p, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  SimTK::State& s = p.state;
  const SimTK::Rotation R(SimTK::Quaternion(SimTK::Vec4(U(rng), U(rng), U(rng), U(rng) + 1e-3)));
  p.free.setQToFitRotation(s, R);
  const Vec3 c = R * kCentreB;
  const double gap = 0.4 * kRadius * U(rng);  // > 0: above
  p.free.setQToFitTranslation(s, Vec3(U(rng), U(rng), kHeight + kRadius + gap - c[2]));
  const double scale = std::pow(10.0, -4 + 5 * (0.5 + 0.5 * U(rng)));  // 1e-4 .. 10 m/s
  Vec3 w(U(rng), U(rng), U(rng)), v(U(rng), U(rng), U(rng));
  if (U(rng) > 0.6) {  // the contact point at rest: no slip, no penetration rate
    w = Vec3(0);
    v = Vec3(0);
  }
  p.free.setUToFitAngularVelocity(s, 10 * scale * w);
  p.free.setUToFitLinearVelocity(s, scale * v);
  p.system.realize(s, SimTK::Stage::Acceleration);
}

struct Agreement {
  int states = 0, contacts = 0, pulling = 0, sliding = 0, count_mismatch = 0;
  double worst = 0;  // the largest relative difference of any quantity
};

double rel(double a, double b, double scale) { return std::abs(a - b) / scale; }

Agreement compare(Pair& p, int states, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Agreement a;
  for (int k = 0; k < states; ++k, ++a.states) {
    randomState(p, rng);
    const SimTK::State& s = p.state;
    const std::vector<host::SphereContact>& ours = p.ground->contacts(s);
    const int theirs = p.contact.getNumContactForces(s);
    if (int(ours.size()) != theirs) {
      ++a.count_mismatch;
      continue;
    }
    if (theirs == 0) continue;
    ++a.contacts;
    const SimTK::ContactForce& cf = p.contact.getContactForce(s, 0);
    const host::SphereContact& c = ours[0];
    // The subsystem reports the force on surface 2, the sphere (its tracker's order).
    const Vec3 F = cf.getForceOnSurface2()[1];
    const double fscale = std::max(F.norm(), c.force.norm()) + 1e-300;
    if (F.norm() == 0) ++a.pulling;
    if (std::abs(F[0]) + std::abs(F[1]) > 0.5 * std::abs(F[2])) ++a.sliding;
    a.worst = std::max(a.worst, (F - c.force).norm() / fscale);
    a.worst = std::max(a.worst, (cf.getContactPoint() - c.point).norm() / kRadius);
    const double pe = cf.getPotentialEnergy(), loss = cf.getPowerDissipation();
    a.worst = std::max(a.worst, rel(pe, c.potential_energy, std::abs(pe) + 1e-300));
    a.worst = std::max(a.worst, rel(loss, c.power_dissipated, std::abs(loss) + 1e-300));
    BOOST_TEST(cf.getForceOnSurface2()[0].norm() == 0);  // no moment about the point
  }
  return a;
}

}  // namespace

BOOST_AUTO_TEST_CASE(agrees_with_simbody_compliant_contact_on_random_states) {
  Pair p;
  const Agreement a = compare(p, 4000, 7);
  BOOST_TEST_MESSAGE("contacts " << a.contacts << ", pulling " << a.pulling << ", sliding "
                     << a.sliding << ", worst " << a.worst);
  BOOST_TEST(a.count_mismatch == 0);
  // Each regime drawn often enough to be compared.
  BOOST_TEST(a.contacts > 1000);
  BOOST_TEST(a.pulling > 50);
  BOOST_TEST(a.sliding > 200);
  BOOST_TEST(a.worst < 1e-12);
}

BOOST_AUTO_TEST_CASE(the_dissipated_power_is_what_both_integrate) {
  // The subsystem's z derivative is the sum of its contacts' dissipated power; the ground
  // contact's must be the same number.
  Pair p;
  std::mt19937_64 rng(11);
  int compared = 0;
  for (int k = 0; k < 500; ++k) {
    randomState(p, rng);
    const SimTK::Vector& zdot = p.state.getZDot();
    double theirs = 0;
    for (int i = 0; i < p.contact.getNumContactForces(p.state); ++i)
      theirs += p.contact.getContactForce(p.state, i).getPowerDissipation();
    double ours = 0;
    for (const host::SphereContact& c : p.ground->contacts(p.state)) ours += c.power_dissipated;
    BOOST_TEST(std::abs(ours - theirs) <= 1e-12 * (std::abs(theirs) + 1e-300));
    // Two z: the subsystem's and the ground contact's; their derivatives sum both powers.
    BOOST_TEST_REQUIRE(zdot.size() == 2);
    BOOST_TEST(std::abs(zdot[0] + zdot[1] - (ours + theirs)) <= 1e-12 * (ours + theirs + 1e-300));
    compared += theirs > 0;
  }
  BOOST_TEST(compared > 100);
}

BOOST_AUTO_TEST_CASE(a_contact_wrong_in_one_parameter_disagrees) {
  // The comparison can fail: each parameter of the ground contact made 1 % wrong in turn.
  double host::ContactModel::*fields[] = {
      &host::ContactModel::stiffness,        &host::ContactModel::dissipation,
      &host::ContactModel::static_friction,  &host::ContactModel::dynamic_friction,
      &host::ContactModel::viscous_friction, &host::ContactModel::transition_velocity};
  for (double host::ContactModel::*field : fields) {
    host::ContactModel wrong = model();
    wrong.*field *= field == &host::ContactModel::dynamic_friction ? 0.99 : 1.01;
    Pair p(wrong);
    const Agreement a = compare(p, 400, 7);
    BOOST_TEST(a.worst > 1e-6, "a 1 % change passed: worst " << a.worst);
  }
}

BOOST_AUTO_TEST_CASE(a_drop_closes_the_contact_books) {
  // The body falls from 1 cm onto the ground with a spin and a sideways speed; it lands,
  // slides and comes to rest.  Both contacts push it (each the same force), so the energy
  // it loses, KE + m g z + both contacts' potential energies, is both dissipated energies,
  // and the two dissipated energies, integrated from the two z derivatives, are equal.
  // (It lands at 0.44 m/s: no contact pulls apart faster than 1 / (1.5 c) = 0.95 m/s, the
  // speed at which the force would drop to zero with energy still stored.)
  Pair p;
  SimTK::State& s = p.state;
  p.free.setQToFitTranslation(s, Vec3(0, 0, kHeight + kRadius + 0.01 - kCentreB[2]));
  p.free.setUToFitAngularVelocity(s, Vec3(0.5, -2, 1));
  p.free.setUToFitLinearVelocity(s, Vec3(0.3, 0.1, 0));
  auto energy = [&](const SimTK::State& x) {
    p.system.realize(x, SimTK::Stage::Acceleration);
    double pe_subsystem = 0;
    for (int i = 0; i < p.contact.getNumContactForces(x); ++i)
      pe_subsystem += p.contact.getContactForce(x, i).getPotentialEnergy();
    return p.system.calcKineticEnergy(x) +
           p.matter.calcSystemMass(x) * 9.81 * p.matter.calcSystemMassCenterLocationInGround(x)[2] +
           pe_subsystem + p.ground->potentialEnergy(x);
  };
  SimTK::RungeKuttaMersonIntegrator integ(p.system);
  integ.setAccuracy(1e-9);
  SimTK::TimeStepper ts(p.system, integ);
  ts.initialize(s);
  const double E0 = energy(ts.getState());
  ts.stepTo(0.3);
  const SimTK::State& e = ts.getState();
  const double E1 = energy(e);
  const double ours = p.ground->dissipatedEnergy(e), theirs = p.contact.getDissipatedEnergy(e);
  BOOST_TEST(ours > 1e-3);  // it landed and slid: most of m g h = 0.098 J
  BOOST_TEST(std::abs(ours - theirs) <= 1e-9 * theirs, "ours " << ours << " theirs " << theirs);
  BOOST_TEST(std::abs(E0 - E1 - (ours + theirs)) <= 1e-6 * (ours + theirs),
             "E0 " << E0 << " E1 " << E1 << " dissipated " << ours + theirs);
}

BOOST_AUTO_TEST_CASE(refuses_an_impossible_contact_naming_the_field) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  auto refusal = [&](host::ContactModel m, double height, double radius) -> std::string {
    try {
      host::GroundContact(forces, m, height, {{SimTK::MobilizedBodyIndex(1), Vec3(0), radius}});
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  auto with = [](double host::ContactModel::*field, double value) {
    host::ContactModel m = model();
    m.*field = value;
    return m;
  };
  BOOST_TEST(refusal(model(), kHeight, kRadius).empty());
  BOOST_TEST(refusal(with(&host::ContactModel::stiffness, 0), kHeight, kRadius).find("stiffness") != std::string::npos);
  BOOST_TEST(refusal(with(&host::ContactModel::dissipation, std::nan("")), kHeight, kRadius).find("dissipation") != std::string::npos);
  BOOST_TEST(refusal(with(&host::ContactModel::transition_velocity, -1), kHeight, kRadius).find("transition_velocity") != std::string::npos);
  BOOST_TEST(refusal(with(&host::ContactModel::static_friction, 0.1), kHeight, kRadius).find("static_friction") != std::string::npos);
  BOOST_TEST(refusal(with(&host::ContactModel::viscous_friction, -0.1), kHeight, kRadius).find("viscous_friction") != std::string::npos);
  BOOST_TEST(refusal(model(), std::nan(""), kRadius).find("ground_height") != std::string::npos);
  BOOST_TEST(refusal(model(), kHeight, 0).find("spheres[0].radius") != std::string::npos);
}
