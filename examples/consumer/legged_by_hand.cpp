// A legged robot built by hand in plain Simbody (no model file): a box trunk on a Free
// mobilizer, four legs of two Pin joints (hip and knee, about the trunk's y axis) and
// sphere feet on a CompliantContactSubsystem.  It is described to the host as a
// host::LeggedSystem, law (22) runs in it, 1 s is simulated from a perturbed stance by
// sim::runHosted (each output State recorded as a sim::Sample), and the suite's checks run
// on the samples.
// Exits 0 when every gating check passes.
#include <walker/controller/simbody/host.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/simulation/simulation.hpp>

#include <Simbody.h>

#include <iostream>
#include <vector>

using namespace SimTK;
namespace host = walker::host;

int main() {
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  Force::Gravity gravity(forces, matter, -ZAxis, 9.81);
  ContactTrackerSubsystem tracker(system);
  CompliantContactSubsystem contact(system, tracker);
  contact.setTransitionVelocity(0.05);
  contact.setTrackDissipatedEnergy(true);
  const ContactMaterial material(2e6, 1.0, 0.9, 0.7, 0.0);  // stiffness, dissipation, friction

  // The trunk: 0.6 kg, 0.3 x 0.2 x 0.05 m, floating.
  const Vec3 half(0.15, 0.1, 0.025);
  Body::Rigid trunk(MassProperties(0.6, Vec3(0), UnitInertia::brick(half)));
  MobilizedBody::Free base(matter.Ground(), Transform(), trunk, Transform());

  // Each leg: a hip and a knee Pin about y (a Pin turns about z of its frames), links of
  // 0.12 m and 0.05 kg hanging down, a 15 mm sphere foot at the lower link's end.
  const double link = 0.12, foot_radius = 0.015;
  const Rotation about_y(-Pi / 2, XAxis);  // takes the frames' z onto the trunk's y
  Body::Rigid segment(MassProperties(0.05, Vec3(0, 0, -link / 2),
                                     UnitInertia::cylinderAlongZ(0.01, link / 2)
                                         .shiftFromCentroid(Vec3(0, 0, link / 2))));  // to the origin
  const ContactCliqueId feet_clique = ContactSurface::createNewContactClique();
  host::LeggedSystem robot(system, forces, contact, tracker, base.getMobilizedBodyIndex());
  const char* legs[4] = {"front_left", "front_right", "rear_left", "rear_right"};
  for (int i = 0; i < 4; ++i) {
    const Vec3 hip_at(i < 2 ? 0.12 : -0.12, i % 2 == 0 ? 0.12 : -0.12, 0);
    MobilizedBody::Pin upper(base, Transform(about_y, hip_at), segment, Transform(about_y));
    MobilizedBody::Pin lower(upper, Transform(about_y, Vec3(0, 0, -link)), segment,
                             Transform(about_y));
    ContactSurface sphere(ContactGeometry::Sphere(foot_radius), material);
    sphere.joinClique(feet_clique);
    lower.updBody().addContactSurface(Transform(Vec3(0, 0, -link)), sphere);
    const std::string leg = legs[i];
    robot.joints.push_back({leg + "_hip", upper.getMobilizedBodyIndex(), -1.5, 1.5, 2.0, 10.0});
    robot.joints.push_back({leg + "_knee", lower.getMobilizedBodyIndex(), -2.5, 2.5, 2.0, 10.0});
    robot.feet.push_back({leg, lower.getMobilizedBodyIndex(), Vec3(0, 0, -link), foot_radius});
    robot.posture.insert(robot.posture.end(), {0.4, -0.8});  // knees bent
  }
  // The ground: a half-space whose outward normal (-x of its frame) is turned to +z.
  matter.Ground().updBody().addContactSurface(Transform(Rotation(Pi / 2, YAxis), Vec3(0)),
                                              ContactSurface(ContactGeometry::HalfSpace(), material));
  robot.bodies = host::movingBodies(matter);
  robot.gravity = 9.81;

  // The host with law (22), τ = K_P e - K_D q̇ + v m g ż_c, sampled at 2 kHz.
  host::HostOptions ho;
  ho.law.id = walker::control::LawId::eq22;
  ho.law.gains = walker::control::Gains::defaults(robot.jointCount());
  ho.law.gains.K_P.setConstant(4.0);
  ho.mode = host::Mode::sampled;
  ho.rate_hz = 2000;
  host::ControllerHost host(robot, ho);
  State s = system.realizeTopology();

  // Standing: the posture, the feet lowered 0.2 mm into the ground, then a push: the
  // joints and the trunk moving.
  for (int k = 0; k < robot.jointCount(); ++k)
    matter.getMobilizedBody(robot.joints[k].body).setOneQ(s, 0, robot.posture[k]);
  system.realize(s, Stage::Position);
  double lowest = Infinity;
  for (const host::Foot& f : robot.feet)
    lowest = std::min(lowest, matter.getMobilizedBody(f.body).findStationLocationInGround(s, f.centre_B)[2] -
                                  f.radius);
  base.setQToFitTranslation(s, Vec3(0, 0, -lowest - 2e-4));
  for (int k = 0; k < robot.jointCount(); ++k)
    matter.getMobilizedBody(robot.joints[k].body).setOneU(s, 0, k % 2 ? -0.3 : 0.3);
  base.setUToFitLinearVelocity(s, Vec3(0.05, 0, 0));

  // 1 s, a sample every 10 ms (a whole number of control periods: each is replayed).
  walker::sim::SimOptions so;
  so.duration = 1.0;
  so.integrator = walker::sim::IntegratorKind::rk_merson;
  so.accuracy = 1e-6;
  std::vector<walker::sim::Sample> samples;
  const walker::sim::RunResult run = walker::sim::runHosted(
      host, s, so, [&](const walker::sim::Sample& x) { samples.push_back(x); });
  if (!run.finished) {
    std::cerr << "the run stopped: " << run.stop_reason << "\n";
    return 1;
  }

  // The suite's checks on the trajectory.
  walker::verify::CheckOptions co;
  co.accuracy = 1e-6;
  co.law = host.options().law;
  co.mode = host.options().mode;
  co.robot_energy = robot.totalMass() * robot.gravity * samples.front().com[2];
  const walker::verify::TrialChecks c = walker::verify::runChecks(host.law(), samples, co, false, false);
  std::cout << "hand-built quadruped (" << robot.jointCount() << " joints, " << robot.totalMass()
            << " kg) under eq22 for " << run.t_end << " s (" << run.wall_seconds
            << " s wall): trunk from "
            << samples.front().trunk_pos[2] << " m to " << samples.back().trunk_pos[2] << " m, "
            << samples.back().feet_in_contact << " feet down\n";
  for (const walker::verify::CheckInfo& k : walker::verify::kChecks) {
    const walker::verify::CheckResult& r = c.*k.member;
    std::cout << "  " << k.name << ": "
              << (!r.ran ? "not run" : r.pass ? "pass" : r.gating ? "FAIL" : "fails (a finding, not a gate)");
    if (r.ran) std::cout << " (worst " << r.worst << ", tolerance " << r.tol << ")";
    if (!r.detail.empty()) std::cout << ": " << r.detail;
    std::cout << "\n";
  }
  return c.gatingPassed() ? 0 : 1;
}
