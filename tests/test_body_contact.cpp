// Whole-body contact (model::groundContactSpheres, the host's W_body, plausibility's
// "on the ground"): every body that carries no foot touches the ground with its shapes or
// the box of its inertia, the ground's work on it is booked as the ledger term W_body, and
// a robot that falls lands on its trunk instead of passing through the floor.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include <walker/model/robot.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/simulation/recorder.hpp>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;

namespace {

model::RobotBody body(const std::string& name, int parent, double mass) {
  model::RobotBody b;
  b.name = name;
  b.parent = parent;
  b.inertial.mass = mass;
  b.joint.spec.name = name + "_joint";
  return b;
}

// The inertia about the centre of a uniform box of mass m and sides a, in its own axes.
Eigen::Matrix3d boxInertia(double m, const Eigen::Vector3d& a) {
  return Eigen::Vector3d(m / 12 * (a.y() * a.y() + a.z() * a.z()),
                         m / 12 * (a.x() * a.x() + a.z() * a.z()),
                         m / 12 * (a.x() * a.x() + a.y() * a.y()))
      .asDiagonal();
}

}  // namespace

// The box of a body's inertia: a uniform box with its sides has the body's inertia (rotated
// back by its pose: an independent identity), centred on its centre of mass.
BOOST_AUTO_TEST_CASE(the_inertia_box_has_the_bodys_inertia) {
  model::BodySpec b;
  b.mass = 3.0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d I = R * boxInertia(3.0, {0.4, 0.2, 0.1}) * R.transpose();
  b.inertia = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
  b.com = {0.01, -0.02, 0.03};
  const model::InertiaBox box = model::inertiaBox(b);
  BOOST_TEST_REQUIRE(box.valid);
  const Eigen::Matrix3d Rb = box.rotation;
  BOOST_TEST((Rb.transpose() * Rb - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  BOOST_TEST(Rb.determinant() > 0);
  const Eigen::Matrix3d I_box = Rb * boxInertia(3.0, box.size) * Rb.transpose();
  BOOST_TEST((I_box - I).norm() < 1e-12 * I.norm(), "inertia of the box " << I_box);
  BOOST_TEST((box.centre - Eigen::Vector3d(0.01, -0.02, 0.03)).norm() < 1e-15);
  model::BodySpec massless;
  BOOST_TEST(!model::inertiaBox(massless).valid);
}

// The spheres: a sphere shape as itself; a box as the spheres of its smallest half-side in
// its corners, inside it and touching its faces; a cylinder as its bounding box; nothing on
// a foot's body or on a massless body without shapes.
BOOST_AUTO_TEST_CASE(spheres_fill_the_corners_of_each_shape_and_skip_the_feet) {
  model::Robot r;
  r.bodies.push_back(body("trunk", -1, 3.0));
  r.bodies[0].inertial.inertia = {0.1, 0.1, 0.1, 0, 0, 0};
  model::BodyShape box;
  box.kind = model::ShapeKind::box;
  box.size = {0.4, 0.2, 0.1};
  box.origin.xyz = {0.05, 0, 0};
  box.origin.rpy = {0, 0, 0.5};
  r.bodies[0].shapes = {box};
  r.bodies.push_back(body("thigh", 0, 0.5));
  model::BodyShape cyl;
  cyl.kind = model::ShapeKind::cylinder;
  cyl.radius = 0.02;
  cyl.length = 0.2;
  cyl.origin.xyz = {0, 0, -0.1};
  model::BodyShape ball;
  ball.kind = model::ShapeKind::sphere;
  ball.radius = 0.03;
  ball.origin.xyz = {0.01, 0.02, 0.03};
  r.bodies[1].shapes = {cyl, ball};
  r.bodies.push_back(body("calf", 1, 0.3));  // carries the foot
  r.bodies.push_back(body("sensor", 0, 0.0));  // no mass, no shapes
  r.joint_bodies = {1, 2, 3};
  r.feet.push_back({"foot", 2, {0, 0, -0.2}, 0.02});

  const std::vector<model::ContactSphere> spheres = model::groundContactSpheres(r);
  // The trunk's box, half-sides 0.2, 0.1, 0.05: radius 0.05, its z inset zero, so four
  // spheres.  The thigh's cylinder, a 0.04 x 0.04 x 0.2 box: radius 0.02, its x and y
  // insets zero, so two spheres on its axis; then its ball.
  BOOST_TEST_REQUIRE(spheres.size() == 7u);
  const Eigen::Isometry3d X = model::transform(box.origin);
  for (int k = 0; k < 4; ++k) {
    BOOST_TEST(spheres[k].body == 0);
    BOOST_TEST(spheres[k].radius == 0.05);
    // In the box's frame: |x| = 0.2 - 0.05, |y| = 0.1 - 0.05, |z| = 0: inside, touching.
    const Eigen::Vector3d c = X.inverse() * spheres[k].centre;
    BOOST_TEST(std::abs(std::abs(c.x()) - 0.15) < 1e-12);
    BOOST_TEST(std::abs(std::abs(c.y()) - 0.05) < 1e-12);
    BOOST_TEST(std::abs(c.z()) < 1e-12);
  }
  for (int k = 4; k < 6; ++k) {
    BOOST_TEST(spheres[k].body == 1);
    BOOST_TEST(spheres[k].radius == 0.02);
    BOOST_TEST(spheres[k].centre.head<2>().norm() < 1e-15);
  }
  BOOST_TEST(std::abs(spheres[4].centre.z() - spheres[5].centre.z()) == 0.16,
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(spheres[6].radius == 0.03);
  BOOST_TEST((spheres[6].centre - Eigen::Vector3d(0.01, 0.02, 0.03)).norm() < 1e-15);
}

namespace {

struct Run {
  std::vector<sim::Sample> samples;
  verify::CheckOptions options;
  bool finished = false;
};

// The arachnid under PD with its gains divided by 1000: it sinks onto its trunk.
// Continuous, CPodes at 1e-8 (the contact of a brick is stiff).
Run collapse(double duration) {
  const model::Morphology m = model::preset("arachnid");
  host::HostOptions ho;
  ho.law.id = control::LawId::pd;
  ho.law.gains = control::Gains::defaults(m.jointCount());
  ho.law.gains.K_P /= 1000;
  ho.law.gains.K_D /= 1000;
  sim::SimOptions so;
  so.duration = duration;
  so.accuracy = 1e-8;
  sim::Simulation simulation(m, ho, so);
  Run run;
  run.finished = simulation.run([&](const sim::Sample& x) { run.samples.push_back(x); }).finished;
  run.options.accuracy = so.accuracy;
  run.options.law = simulation.host().options().law;
  run.options.robot_energy =
      simulation.model().gravityPotential(simulation.model().standingState());
  run.options.plausibility = sim::plausibilityLimits(
      simulation.host(), simulation.model().standingState(), sim::bodyNames(m));
  return run;
}

}  // namespace

// Standing, no body touches: whole-body contact changes nothing for a robot on its feet.
BOOST_AUTO_TEST_CASE(a_standing_walker_touches_with_its_feet_only) {
  for (const char* preset : {"arachnid", "mammal"}) {
    const model::Morphology m = model::preset(preset);
    host::HostOptions ho;
    ho.law.id = control::LawId::pd;
    ho.law.gains = control::Gains::defaults(m.jointCount());
    sim::SimOptions so;
    so.duration = 0.3;
    sim::Simulation simulation(m, ho, so);
    double touch = 0, work = 0;
    simulation.run([&](const sim::Sample& x) {
      for (double f : x.body_ground_force) touch = std::max(touch, std::abs(f));
      work = std::max(work, std::abs(x.ledger.W_body));
    });
    BOOST_TEST(touch == 0.0, preset);
    BOOST_TEST(work == 0.0, preset);
  }
}

// Falling, it lands on its bodies: they carry it above the floor, the ground's work on
// them is booked as W_body, and plausibility names the body on the ground.  Two
// independent books close with W_body: the contact subsystem's own (its potential energy
// and dissipation: W_c + W_body + ΔPE_contact + E_dissipated = 0) and the physics balance.
// The decisive pair: the same samples with W_body dropped (a ledger that forgets the
// bodies' contact) fail both by about |W_body|, and fail the physics check.
BOOST_AUTO_TEST_CASE(a_collapsing_walker_lands_on_its_bodies_and_books_their_work) {
  Run run = collapse(1.5);
  BOOST_TEST_REQUIRE(run.finished);
  const sim::Sample& first = run.samples.front();
  const sim::Sample& last = run.samples.back();
  double lowest = 1;
  for (std::size_t b = 0; 7 * b + 2 < last.body_pose.size(); ++b)
    lowest = std::min(lowest, last.body_pose[7 * b + 2]);
  BOOST_TEST(lowest > 0.0, "a body origin at z = " << lowest);
  double carried = 0;
  for (double f : last.body_ground_force) carried += f;
  BOOST_TEST(carried > 0.2 * last.weight, "the bodies carry " << carried << " N");
  const double W_body = last.ledger.W_body;
  BOOST_TEST(W_body < -1e-3, "W_body " << W_body);
  auto books = [&](const sim::Sample& a, const sim::Sample& b) {
    return (b.ledger.W_c - a.ledger.W_c) + (b.ledger.W_body - a.ledger.W_body) +
           (b.potential_contact - a.potential_contact) +
           (b.dissipated_contact - a.dissipated_contact);
  };
  BOOST_TEST(std::abs(books(first, last)) < 1e-4 * std::abs(W_body),
             "contact books " << books(first, last) << " J, W_body " << W_body << " J");
  double drift = 0;
  for (const sim::Sample& x : run.samples)
    drift = std::max(drift, std::abs(x.physicsEnergy() - first.physicsEnergy()));
  BOOST_TEST(drift < 1e-3 * std::abs(W_body), "physics drift " << drift << " J");

  const control::LawInfo& info = control::lawInfo(control::LawId::pd);
  const verify::TrialChecks c = verify::runChecks(info, run.samples, run.options, false, false);
  BOOST_TEST(!c.plausible.pass);
  BOOST_TEST(c.plausible.detail.find("on the ground, carrying") != std::string::npos,
             c.plausible.detail);

  for (sim::Sample& x : run.samples) {
    x.ledger.W_body = 0;
    x.ledger_rate.W_body = 0;
  }
  BOOST_TEST(std::abs(books(first, run.samples.back())) > 0.5 * std::abs(W_body));
  const verify::TrialChecks w = verify::runChecks(info, run.samples, run.options, false, false);
  BOOST_TEST(!w.physics.pass, "a ledger without W_body passed physics: " << w.physics.worst);
  BOOST_TEST(w.physics.worst > 0.5 * std::abs(W_body));
}
