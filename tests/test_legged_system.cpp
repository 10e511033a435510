// Tests of system/legged_system.cpp and of the host on a System it did not
// build: a tripod made here in plain Simbody (hip Pins and telescopic Slider shanks), the
// host's measurement against the dense one at random States, a hosted run recorded with
// sim::Recorder and passed by the checks, and descriptions that validate refuses.
#include <boost/test/unit_test.hpp>

#include <random>

#include <walker/controller/simbody/host.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/simulation/recorder.hpp>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;
using SimTK::Vec3;

namespace {

// Three legs 120° apart; each a hip Pin about the trunk's y axis and a Slider along the
// upper link, a 12 mm sphere foot at the shank's end.  `ball_hip` puts leg 0's hip on a
// Ball mobilizer instead (three u: not an actuated joint).
struct Tripod {
  explicit Tripod(bool ball_hip = false)
      : matter(system), forces(system), gravity(forces, matter, -SimTK::ZAxis, 9.81),
        tracker(system), contact(system, tracker) {
    contact.setTransitionVelocity(0.05);
    contact.setTrackDissipatedEnergy(true);
    const SimTK::ContactMaterial material(2e6, 1.0, 0.9, 0.7, 0.0);
    SimTK::Body::Rigid trunk(SimTK::MassProperties(
        0.8, Vec3(0.01, 0, 0), SimTK::UnitInertia::brick(0.1, 0.1, 0.02)));
    base = SimTK::MobilizedBody::Free(matter.Ground(), SimTK::Transform(), trunk, SimTK::Transform());
    const SimTK::Rotation pin_y(-SimTK::Pi / 2, SimTK::XAxis);   // a Pin's z onto y
    const SimTK::Rotation slide_down(SimTK::Pi / 2, SimTK::YAxis);  // a Slider's x onto -z
    SimTK::Body::Rigid upper(SimTK::MassProperties(0.05, Vec3(0, 0, -0.05),
                                                   SimTK::UnitInertia::cylinderAlongZ(0.01, 0.05)
                                                       .shiftFromCentroid(Vec3(0, 0, 0.05))));
    SimTK::Body::Rigid shank(SimTK::MassProperties(0.04, Vec3(0, 0, -0.04),
                                                   SimTK::UnitInertia::cylinderAlongZ(0.008, 0.04)
                                                       .shiftFromCentroid(Vec3(0, 0, 0.04))));
    const SimTK::ContactCliqueId clique = SimTK::ContactSurface::createNewContactClique();
    std::vector<host::ActuatedJoint> joints;
    // A joint with its limits and the default stops.
    const auto joint = [](std::string name, SimTK::MobilizedBodyIndex body, double lo, double hi,
                          double torque_limit, double speed_limit) {
      host::ActuatedJoint j;
      j.name = std::move(name);
      j.body = body;
      j.lower = lo;
      j.upper = hi;
      j.torque_limit = torque_limit;
      j.speed_limit = speed_limit;
      return j;
    };
    for (int i = 0; i < 3; ++i) {
      const double a = SimTK::Pi / 2 + i * 2 * SimTK::Pi / 3;
      const Vec3 hip(0.1 * std::cos(a), 0.1 * std::sin(a), 0);
      SimTK::MobilizedBody thigh;
      if (ball_hip && i == 0)
        thigh = SimTK::MobilizedBody::Ball(base, SimTK::Transform(hip), upper, SimTK::Transform());
      else
        thigh = SimTK::MobilizedBody::Pin(base, SimTK::Transform(pin_y, hip), upper,
                                          SimTK::Transform(pin_y));
      SimTK::MobilizedBody::Slider leg(thigh, SimTK::Transform(slide_down, Vec3(0, 0, -0.1)), shank,
                                       SimTK::Transform(slide_down));
      SimTK::ContactSurface sphere(SimTK::ContactGeometry::Sphere(0.012), material);
      sphere.joinClique(clique);
      leg.updBody().addContactSurface(SimTK::Transform(Vec3(0, 0, -0.08)), sphere);
      const std::string name = "leg" + std::to_string(i);
      joints.push_back(joint(name + "_hip", thigh.getMobilizedBodyIndex(), -1, 1, 2.0, 10.0));
      joints.push_back(joint(name + "_shank", leg.getMobilizedBodyIndex(), -0.03, 0.03, 50.0, 1.0));
      feet.push_back({name, leg.getMobilizedBodyIndex(), Vec3(0, 0, -0.08), 0.012});
    }
    matter.Ground().updBody().addContactSurface(
        SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0, 0, ground)),
        SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), material));
    description = std::make_unique<host::LeggedSystem>(system, forces, contact, tracker,
                                                       base.getMobilizedBodyIndex());
    description->joints = joints;
    description->feet = feet;
    description->bodies = host::movingBodies(matter);
    description->posture = std::vector<double>(6, 0.0);
    description->ground_height = ground;
  }

  /// Hip and shank gains: N m/rad for the Pins, N/m for the Sliders.
  control::Gains gains() const {
    control::Gains g = control::Gains::defaults(6);
    for (int k = 0; k < 6; ++k) {
      g.K_P[k] = k % 2 ? 400.0 : 4.0;
      g.K_D[k] = k % 2 ? 2.0 : 0.05;
    }
    return g;
  }

  /// The posture plus `dq`, the trunk turned by (roll, pitch, yaw), lowered until the
  /// lowest foot is `press` into the ground.
  SimTK::State place(SimTK::State s, const std::vector<double>& dq, double roll, double pitch,
                     double yaw, double press) {
    for (int k = 0; k < 6; ++k)
      matter.getMobilizedBody(description->joints[k].body).setOneQ(s, 0, dq[k]);
    const SimTK::Rotation R(SimTK::BodyRotationSequence, yaw, SimTK::ZAxis, pitch, SimTK::YAxis,
                            roll, SimTK::XAxis);
    base.setQToFitTransform(s, SimTK::Transform(R, Vec3(0)));
    system.realize(s, SimTK::Stage::Position);
    double lowest = SimTK::Infinity;
    for (const host::Foot& f : feet)
      lowest = std::min(lowest, matter.getMobilizedBody(f.body).findStationLocationInGround(s, f.centre_B)[2] -
                                    f.radius);
    base.setQToFitTransform(s, SimTK::Transform(R, Vec3(0, 0, ground - lowest - press)));
    return s;
  }

  const double ground = 0.02;  // a raised ground: the gravity potential's zero moves with it
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::Force::Gravity gravity;
  SimTK::ContactTrackerSubsystem tracker;
  SimTK::CompliantContactSubsystem contact;
  SimTK::MobilizedBody::Free base;
  std::vector<host::Foot> feet;
  std::unique_ptr<host::LeggedSystem> description;
};

host::HostOptions options(const Tripod& t, control::LawId law, host::Mode mode) {
  host::HostOptions ho;
  ho.law.id = law;
  ho.law.gains = t.gains();
  ho.mode = mode;
  ho.rate_hz = 2000;
  return ho;
}

void expectRefused(const host::LeggedSystem& d, const std::string& words) {
  try {
    host::validate(d);
    BOOST_ERROR("accepted a description that should name " << words);
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find(words) != std::string::npos, e.what());
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(validate_names_what_is_wrong) {
  Tripod t;
  host::validate(*t.description);
  auto changed = [&](auto f) {
    host::LeggedSystem d = *t.description;
    f(d);
    return d;
  };
  expectRefused(changed([&](host::LeggedSystem& d) { d.base = t.feet[0].body; }), "base = ");
  expectRefused(changed([](host::LeggedSystem& d) { d.joints[1].body = d.base; }), "joints[1].body");
  expectRefused(changed([](host::LeggedSystem& d) { d.joints[2].body = d.joints[0].body; }),
                "joints[2].body");
  expectRefused(changed([](host::LeggedSystem& d) { d.joints[3].torque_limit = 0; }),
                "joints[3].torque_limit = 0");
  expectRefused(changed([](host::LeggedSystem& d) { d.posture.pop_back(); }), "posture size = 5");
  expectRefused(changed([](host::LeggedSystem& d) { d.feet[1].radius = 0; }), "feet[1].radius = 0");
  expectRefused(changed([](host::LeggedSystem& d) { d.bodies.pop_back(); }), "bodies size = 6");
  expectRefused(changed([](host::LeggedSystem& d) { d.bodies[0].mass = -1; }), "bodies[0].mass = -1");
  expectRefused(changed([](host::LeggedSystem& d) { d.feet[0].body = SimTK::MobilizedBodyIndex(40); }),
                "feet[0].body = 40");
  expectRefused(changed([](host::LeggedSystem& d) { d.gravity = 0; }), "gravity = 0");
  // The host refuses the same description before adding anything to the System.
  host::LeggedSystem no_feet = *t.description;
  no_feet.feet.clear();
  BOOST_CHECK_THROW(host::ControllerHost(no_feet, options(t, control::LawId::eq22,
                                                          host::Mode::continuous)),
                    std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(an_actuated_mobilizer_needs_one_q_and_one_u) {
  Tripod t(true);
  host::ControllerHost host(*t.description, options(t, control::LawId::eq22, host::Mode::continuous));
  try {
    t.system.realizeTopology();
    BOOST_ERROR("a Ball hip was accepted as an actuated joint");
  } catch (const std::exception& e) {
    BOOST_TEST(std::string(e.what()).find("joints[0] ('leg0_hip') has 4 q and 3 u") != std::string::npos,
               e.what());
  }
}

BOOST_AUTO_TEST_CASE(the_host_measures_a_hand_built_system_as_the_dense_way_does) {
  Tripod t;
  host::HostOptions ho = options(t, control::LawId::eq8, host::Mode::continuous);
  ho.measure_everything = true;
  host::ControllerHost host(*t.description, ho);
  const SimTK::State s0 = t.system.realizeTopology();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  verify::DenseScratch scratch;
  control::Measurement dense(6, 3);
  int touching = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // One draw per statement: the order of a call's arguments is the compiler's (GCC and
    // clang differ), and the states must not depend on it.  Even trials stand level in the
    // posture's joint angles (all three feet alike) pressed in by 2-4 mm, so that every
    // foot touches; odd ones bend the legs and tilt, so that mostly the lowest foot does.
    const bool level = trial % 2 == 0;
    std::vector<double> q(6, 0.0);
    if (!level)
      for (int k = 0; k < 6; ++k) q[k] = (k % 2 ? 0.01 : 0.1) * u(rng);
    const double roll = level ? 0.0 : 0.05 * u(rng);
    const double pitch = level ? 0.0 : 0.05 * u(rng);
    const double yaw = SimTK::Pi * u(rng);
    const double press = (level ? 0.003 : 0.001) * (1 + (level ? 0.3 : 1.0) * u(rng));
    SimTK::State s = t.place(s0, q, roll, pitch, yaw, press);
    for (int i = 0; i < s.getNU(); ++i) s.updU()[i] = 0.3 * u(rng);
    host.initialize(s);
    t.system.realize(s, SimTK::Stage::Dynamics);
    verify::denseMeasurement(host.system(), nullptr, s, dense, scratch);
    const verify::Difference d =
        verify::measurementDifference(host.measurement(s), dense, control::Inputs{true, true, true});
    BOOST_TEST(d.max_abs <= 1e-9 * std::max(1.0, d.scale), "trial " << trial << ": " << d.max_abs);
    touching += static_cast<int>(dense.foot_in_contact.sum());
    // The joints are the description's, in its order: q from the Sliders' and Pins' own q.
    for (int k = 0; k < 6; ++k)
      BOOST_TEST(host.measurement(s).q[k] ==
                 t.matter.getMobilizedBody(t.description->joints[k].body).getOneQ(s, 0));
    BOOST_TEST(host.measurement(s).mass == t.description->totalMass());
  }
  // Contacts were measured, not only free flight: every trial has its lowest foot pressed
  // in, and the level ones all three.
  BOOST_TEST(touching >= 40, "feet in contact over the trials: " << touching);
}

BOOST_AUTO_TEST_CASE(a_hosted_run_of_a_hand_built_system_passes_the_checks) {
  for (control::LawId law : {control::LawId::eq22, control::LawId::eq8}) {
    Tripod t;
    const host::HostOptions ho = options(t, law, host::Mode::sampled);
    host::ControllerHost host(*t.description, ho);
    SimTK::State s = t.place(t.system.realizeTopology(), std::vector<double>(6, 0.0), 0.02, -0.02,
                             0.3, 3e-4);
    for (int k = 0; k < 6; ++k)  // hips ±0.3 rad/s, shanks ±3 cm/s
      t.matter.getMobilizedBody(t.description->joints[k].body).setOneU(s, 0, (k % 2 ? 0.03 : 0.3) * (k % 4 ? 1 : -1));
    t.base.setUToFitAngularVelocity(s, Vec3(0.1, -0.1, 0.05));
    sim::SimOptions so;
    so.duration = 0.3;
    so.integrator = sim::IntegratorKind::rk_merson;
    so.accuracy = 1e-6;
    std::vector<sim::Sample> samples;
    const sim::RunResult run =
        sim::runHosted(host, s, so, [&](const sim::Sample& x) { samples.push_back(x); });
    BOOST_TEST_REQUIRE(run.finished, run.stop_reason);
    const sim::Sample& last = samples.back();
    BOOST_TEST_MESSAGE(control::toString(law) << ": " << run.steps << " steps in " << run.wall_seconds << " s, trunk z "
                       << samples.front().trunk_pos[2] << " -> " << last.trunk_pos[2]);
    // (22) keeps it standing; (8), whose -h_j cancels the ground's push on the shanks, lets
    // the legs extend and the tripod hop: a finding about the law, not the host.
    if (law == control::LawId::eq22) BOOST_TEST(last.feet_in_contact == 3);
    BOOST_TEST(last.q.size() == 6u);
    BOOST_TEST(last.body_pose.size() == 7u * 7u);  // the base and the six jointed bodies
    BOOST_TEST(last.potential_gravity ==
               t.description->totalMass() * 9.81 * (last.com[2] - t.ground));
    verify::CheckOptions co;
    co.accuracy = 1e-6;
    co.law = host.options().law;
    co.mode = ho.mode;
    co.robot_energy = samples.front().potential_gravity;
    const verify::TrialChecks c = verify::runChecks(host.law(), samples, co, false, false);
    for (const verify::CheckInfo& k : verify::kChecks) {
      const verify::CheckResult& r = c.*k.member;
      BOOST_TEST((!r.ran || !r.gating || r.pass), control::toString(law) << " " << k.name << ": " << r.detail);
    }
    BOOST_TEST(c.replay.ran);
    BOOST_TEST(c.measurement.ran);
    BOOST_TEST(c.closure.ran);
    BOOST_TEST(c.claims.ran);
    BOOST_TEST(c.gatingPassed(), control::toString(law));
  }
}

BOOST_AUTO_TEST_CASE(the_walker_is_one_legged_system) {
  const model::Morphology morph = model::preset("arachnid");
  model::WalkerModel wm(morph);
  const host::LeggedSystem d = wm.legged();
  host::validate(d);
  BOOST_TEST(d.jointCount() == wm.jointCount());
  BOOST_TEST(d.footCount() == wm.footCount());
  BOOST_TEST(d.totalMass() == wm.totalMass());
  BOOST_TEST(d.posture == wm.posture());
  for (int k = 0; k < wm.jointCount(); ++k) {
    BOOST_TEST(d.joints[k].body == wm.joints()[k].body);
    BOOST_TEST(d.joints[k].torque_limit == wm.joints()[k].torque_limit);
  }
  host::HostOptions ho;
  ho.law.gains = control::Gains::defaults(wm.jointCount());
  host::ControllerHost host(wm.legged(), ho);
  wm.finalize();
  // After finalize (the topology realized, the indices cached) a host is refused.
  BOOST_CHECK_THROW(host::ControllerHost(wm.legged(), host.options()), std::logic_error);
}
