// Tests of model/simbody/walker_model.cpp: the Simbody model built from a morphology, its
// conventions, and the physics balance of hosted runs (docs/theory.md section 5, check 1).
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include <walker/model/simbody/walker_model.hpp>
#include <walker/model/urdf.hpp>

#include <urdf_parser/urdf_parser.h>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;

namespace {

host::HostOptions pdOptions(int n) {
  host::HostOptions o;
  o.law.id = control::LawId::pd;
  o.law.gains = control::Gains::defaults(n);
  return o;
}

// A random State of the model: joint angles inside the limits, any base pose and speed.
SimTK::State randomState(model::WalkerModel& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  SimTK::State s = m.standingState();
  std::vector<double> q = m.posture();
  for (size_t k = 0; k < q.size(); ++k) {
    const auto& j = m.joints()[k];
    q[k] = 0.5 * (j.lower + j.upper) + 0.45 * (j.upper - j.lower) * u(rng);
  }
  m.setPose(s, q, 0.3 * u(rng), 0.3 * u(rng), 3 * u(rng), 0.02 * (1 + u(rng)));
  for (int i = 0; i < s.getNU(); ++i) s.updU()[i] = u(rng);
  m.system().realize(s, SimTK::Stage::Velocity);
  return s;
}

struct RunStats {
  sim::RunResult result;
  std::vector<sim::Sample> samples;
};

RunStats run(const model::Morphology& morph, double duration, double accuracy,
             double drop = 0, host::HostOptions ho = {}) {
  if (ho.law.gains.K_P.size() == 0) ho = pdOptions(morph.jointCount());
  sim::SimOptions so;
  so.duration = duration;
  so.accuracy = accuracy;
  so.output_interval = 0.01;
  sim::Simulation simulation(morph, ho, so);
  if (drop > 0) simulation.model().setPose(simulation.initialState(), morph.posture, 0, 0, 0, drop);
  RunStats st;
  st.result = simulation.run([&](const sim::Sample& s) { st.samples.push_back(s); });
  return st;
}

}  // namespace

BOOST_AUTO_TEST_CASE(free_mobilizer_speeds_are_omega_then_v_in_ground) {
  model::WalkerModel m(model::preset("arachnid"));
  m.finalize();
  SimTK::State s = m.standingState();
  // Tilt the base so that "in Ground" and "in the body frame" differ.
  m.setPose(s, m.posture(), 0.4, -0.3, 1.1, 0.1);
  const SimTK::Vec3 w(0.3, -0.7, 1.9), v(0.5, 0.2, -0.4);
  for (int i = 0; i < 3; ++i) {
    s.updU()[m.baseU() + i] = w[i];
    s.updU()[m.baseU() + 3 + i] = v[i];
  }
  m.system().realize(s, SimTK::Stage::Velocity);
  const SimTK::SpatialVec V = m.base().getBodyVelocity(s);
  BOOST_TEST((V[0] - w).norm() < 1e-14);
  BOOST_TEST((V[1] - v).norm() < 1e-14);
  // q: quaternion (4) then position (3); q̇ differs from u.
  BOOST_TEST(m.base().getNumQ(s) == 7);
  BOOST_TEST(m.base().getNumU(s) == 6);
  const SimTK::Vector qdot = s.getQDot();
  BOOST_TEST(std::abs(qdot[m.base().getFirstQIndex(s) + 4] - v[0]) < 1e-14);
  // s_z translates the whole robot up: every body's origin moves at (0, 0, 1).
  s.updU() = m.s_z();
  m.system().realize(s, SimTK::Stage::Velocity);
  for (SimTK::MobilizedBodyIndex b(1); b < m.matter().getNumBodies(); ++b) {
    const SimTK::SpatialVec Vb = m.matter().getMobilizedBody(b).getBodyVelocity(s);
    BOOST_TEST(Vb[0].norm() < 1e-14);
    BOOST_TEST((Vb[1] - SimTK::Vec3(0, 0, 1)).norm() < 1e-14);
  }
}

BOOST_AUTO_TEST_CASE(gravity_generalized_force_is_minus_g_M_sz) {
  std::mt19937_64 rng(12345);
  for (const char* name : {"mammal", "arachnid"}) {
    model::WalkerModel m(model::preset(name));
    m.finalize();
    for (int trial = 0; trial < 5; ++trial) {
      SimTK::State s = randomState(m, rng);
      // Independent reference: the gravity force on every body at its mass centre,
      // through the dense system Jacobian.
      SimTK::Matrix J;
      m.matter().calcSystemJacobian(s, J);  // 6 nb x nu
      SimTK::Vector grav(s.getNU(), 0.0);
      for (SimTK::MobilizedBodyIndex b(1); b < m.matter().getNumBodies(); ++b) {
        const auto& mb = m.matter().getMobilizedBody(b);
        const SimTK::Vec3 r = mb.findMassCenterLocationInGround(s) - mb.getBodyOriginLocation(s);
        const SimTK::Vec3 F(0, 0, -mb.getBodyMass(s) * model::kGravity);
        const SimTK::Vec3 M = r % F;
        for (int i = 0; i < s.getNU(); ++i)
          for (int a = 0; a < 3; ++a)
            grav[i] += J(6 * b + a, i) * M[a] + J(6 * b + 3 + a, i) * F[a];
      }
      SimTK::Matrix M;
      m.matter().calcM(s, M);
      const SimTK::Vector G = model::kGravity * (M * m.s_z());
      const double scale = G.normRMS() * std::sqrt(double(G.size()));
      BOOST_TEST_INFO(name << " trial " << trial);
      BOOST_TEST((grav + G).norm() <= 1e-12 * scale);
      // And the O(n) product used by the host agrees with the dense one.
      SimTK::Vector Ms;
      m.matter().multiplyByM(s, m.s_z(), Ms);
      BOOST_TEST((model::kGravity * Ms - G).norm() <= 1e-12 * scale);
    }
  }
}

BOOST_AUTO_TEST_CASE(presets_mass_and_joint_numbering) {
  const std::vector<std::string> names = {
      "RR_hip_yaw", "RR_hip_pitch", "RR_knee", "FR_hip_yaw", "FR_hip_pitch", "FR_knee",
      "FL_hip_yaw", "FL_hip_pitch", "FL_knee", "RL_hip_yaw", "RL_hip_pitch", "RL_knee"};
  for (const char* preset : {"mammal", "arachnid"}) {
    model::WalkerModel m(model::preset(preset));
    const SimTK::State& s = m.finalize();
    BOOST_TEST_INFO(preset);
    BOOST_TEST(m.jointCount() == 14);
    BOOST_TEST(std::abs(m.matter().calcSystemMass(s) - 1.2) < 1e-12);
    BOOST_TEST(std::abs(m.totalMass() - 1.2) < 1e-12);
    for (int k = 0; k < 12; ++k) BOOST_TEST(m.joints()[k].name == names[k]);
    // Joint 1 is the rear-right hip: its body hangs off the rear segment, behind and to
    // the right of the middle segment's origin at the standing pose.
    SimTK::State st = m.standingState();
    const auto& hip = m.matter().getMobilizedBody(m.joints()[0].body);
    const SimTK::Vec3 p = hip.getBodyOriginLocation(st);
    const SimTK::Vec3 pb = m.base().getBodyOriginLocation(st);
    BOOST_TEST(p[0] < pb[0]);
    BOOST_TEST(p[1] < pb[1]);
    // Joints 2 and 3 are the same leg's pitch and knee, in chain order.
    BOOST_TEST(m.matter().getMobilizedBody(m.joints()[1].body).getParentMobilizedBody()
                   .getMobilizedBodyIndex() == m.joints()[0].body);
    BOOST_TEST(m.matter().getMobilizedBody(m.joints()[2].body).getParentMobilizedBody()
                   .getMobilizedBodyIndex() == m.joints()[1].body);
    // Joints 13 and 14 join the rear and front segments to the base.
    for (int k : {12, 13})
      BOOST_TEST(m.matter().getMobilizedBody(m.joints()[k].body).getParentMobilizedBody()
                     .getMobilizedBodyIndex() == m.base().getMobilizedBodyIndex());
    BOOST_TEST(m.footCount() == 4);
  }
}

BOOST_AUTO_TEST_CASE(round_trip_file_builds_identical_model) {
  for (const char* preset : {"mammal", "arachnid"}) {
    const model::Morphology a = model::preset(preset);
    const model::Morphology b = model::parseMorphology(model::toJson(a), "round trip");
    model::WalkerModel ma(a), mb(b);
    ma.finalize();
    mb.finalize();
    SimTK::State sa = ma.standingState(), sb = mb.standingState();
    BOOST_TEST(sa.getQ().size() == sb.getQ().size());
    for (int i = 0; i < sa.getNQ(); ++i) BOOST_TEST(sa.getQ()[i] == sb.getQ()[i]);
    SimTK::Matrix Ma, Mb;
    ma.matter().calcM(sa, Ma);
    mb.matter().calcM(sb, Mb);
    for (int i = 0; i < Ma.nrow(); ++i)
      for (int j = 0; j < Ma.ncol(); ++j) BOOST_TEST(Ma(i, j) == Mb(i, j));
  }
}

// Physics balance (check 1): KE + PE_gravity - W_act - W_c is constant within
// 10 × accuracy × max(|E|, 1 J), for standing and for a drop from 5 cm.
BOOST_AUTO_TEST_CASE(physics_balance_standing_and_drop, *boost::unit_test::label("slow")) {
  for (double acc : {1e-6, 1e-8}) {
    for (double drop : {0.0, 0.05}) {
      const RunStats st = run(model::preset("arachnid"), 1.0, acc, drop);
      BOOST_TEST_INFO("accuracy " << acc << " drop " << drop);
      BOOST_TEST_REQUIRE(st.result.finished);
      const double e0 = st.samples.front().physicsEnergy();
      double worst = 0, scale = 1.0, worst_books = 0;
      for (const auto& s : st.samples) {
        worst = std::max(worst, std::abs(s.physicsEnergy() - e0));
        scale = std::max(scale, std::abs(s.physicsEnergy()));
        const auto& f = st.samples.front();
        worst_books = std::max(worst_books,
            std::abs(s.ledger.W_c + s.potential_contact - f.potential_contact +
                     s.dissipated_contact - f.dissipated_contact));
      }
      BOOST_TEST_MESSAGE("accuracy " << acc << " drop " << drop << ": balance drift " << worst
                         << " J, contact bookkeeping " << worst_books << " J");
      BOOST_TEST(worst <= 10 * acc * scale);
      // The drop really exercised the balance: energy flowed through the contacts.
      if (drop > 0) {
        BOOST_TEST(std::abs(st.samples.back().ledger.W_c) > 0.1);
        BOOST_TEST(st.samples.back().dissipated_contact > 0.01);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(presets_stand_for_five_seconds, *boost::unit_test::label("slow")) {
  for (const char* preset : {"mammal", "arachnid"}) {
    const model::Morphology morph = model::preset(preset);
    const RunStats st = run(morph, 5.0, 1e-6);
    BOOST_TEST_INFO(preset);
    BOOST_TEST_REQUIRE(st.result.finished);
    // Settled value: the trunk height after the first second.
    const double settled = st.samples[100].trunk_pos[2];
    double worst = 0;
    for (size_t i = 100; i < st.samples.size(); ++i)
      worst = std::max(worst, std::abs(st.samples[i].trunk_pos[2] - settled));
    BOOST_TEST(worst < 0.01);
    const sim::Sample& last = st.samples.back();
    BOOST_TEST(last.feet_in_contact == 4);
    double fz = 0;
    for (int i = 0; i < 4; ++i) fz += last.foot_force[3 * i + 2];
    const double mg = 1.2 * model::kGravity;
    BOOST_TEST(std::abs(fz - mg) < 0.01 * mg);
  }
}

BOOST_AUTO_TEST_CASE(longer_femur_and_six_legs_build_and_stand) {
  nlohmann::json j = nlohmann::json::parse(model::presetJson("arachnid"));
  for (auto& leg : j["legs"]) leg["femur"]["length"] = 1.3 * leg["femur"]["length"].get<double>();
  // Two more legs on the middle segment, copies of the front legs moved back.
  nlohmann::json fr = j["legs"][1], fl = j["legs"][2];
  fr["name"] = "MR";
  fl["name"] = "ML";
  for (auto* leg : {&fr, &fl}) {
    (*leg)["segment"] = "middle";
    (*leg)["mount"]["position"][0] = 0.0;
    const std::string src = leg == &fr ? "FR" : "FL";
    for (const char* joint : {"_hip_yaw", "_hip_pitch", "_knee"})
      j["posture"][(*leg)["name"].get<std::string>() + joint] = j["posture"][src + joint];
  }
  j["legs"].insert(j["legs"].begin() + 2, fr);
  j["legs"].push_back(fl);
  const model::Morphology morph = model::parseMorphology(j.dump(), "six legs");
  BOOST_TEST(morph.jointCount() == 20);
  const RunStats st = run(morph, 2.0, 1e-6);
  BOOST_TEST_REQUIRE(st.result.finished);
  const sim::Sample& last = st.samples.back();
  BOOST_TEST(last.feet_in_contact == 6);
  double fz = 0;
  for (int i = 0; i < 6; ++i) fz += last.foot_force[3 * i + 2];
  const double mg = morph.totalMass() * model::kGravity;
  BOOST_TEST(std::abs(fz - mg) < 0.01 * mg);
  BOOST_TEST(last.trunk_pos[2] > 0.6 * st.samples.front().trunk_pos[2]);
}

BOOST_AUTO_TEST_CASE(two_threads_bit_identical_to_one) {
  const model::Morphology morph = model::preset("mammal");
  auto final_state = [&](double drop) {
    const RunStats st = run(morph, 0.3, 1e-6, drop);
    const sim::Sample& s = st.samples.back();
    std::vector<double> v = s.q;
    v.insert(v.end(), s.qdot.begin(), s.qdot.end());
    v.push_back(s.ledger.W_c);
    v.push_back(s.ledger.W_act);
    return v;
  };
  const auto serial_a = final_state(0.0), serial_b = final_state(0.03);
  std::vector<double> thread_a, thread_b;
  std::thread ta([&] { thread_a = final_state(0.0); });
  std::thread tb([&] { thread_b = final_state(0.03); });
  ta.join();
  tb.join();
  BOOST_TEST(thread_a == serial_a);
  BOOST_TEST(thread_b == serial_b);
}

BOOST_AUTO_TEST_CASE(generated_eight_and_twelve_legs_build_and_stand) {
  for (int legs : {8, 12}) {
    BOOST_TEST_CONTEXT(legs << " legs") {
      const model::Morphology morph = model::withLegCount(model::preset("arachnid"), legs);
      model::WalkerModel wm(morph);
      wm.finalize();
      BOOST_TEST(wm.jointCount() == 3 * legs + 2);
      BOOST_TEST(wm.footCount() == legs);
      BOOST_TEST(wm.nu() == 3 * legs + 2 + 6);
      BOOST_TEST(wm.totalMass() == morph.totalMass(), boost::test_tools::tolerance(1e-12));
      const RunStats st = run(morph, 0.5, 1e-6);
      BOOST_TEST_REQUIRE(st.result.finished, st.result.stop_reason);
      const sim::Sample& last = st.samples.back();
      BOOST_TEST(last.feet_in_contact == legs);
      double fz = 0;
      for (int i = 0; i < legs; ++i) fz += last.foot_force[3 * i + 2];
      const double mg = morph.totalMass() * model::kGravity;
      BOOST_TEST_MESSAGE(legs << " legs: sum F_z " << fz << " N vs m g " << mg << " N, trunk "
                              << st.samples.front().trunk_pos[2] << " -> " << last.trunk_pos[2]
                              << " m, " << st.result.realTimeFactor() << "x real time");
      BOOST_TEST(std::abs(fz - mg) < 0.02 * mg);
      BOOST_TEST(last.trunk_pos[2] > 0.6 * st.samples.front().trunk_pos[2]);
      BOOST_TEST(std::abs(last.trunk_rpy[0]) < 0.05);
      BOOST_TEST(std::abs(last.trunk_rpy[1]) < 0.05);
    }
  }
}

// The exported URDF describes the same robot as the Simbody model: link masses, joint
// count, axes (in the parent link frame), limits and effort limits.
BOOST_AUTO_TEST_CASE(urdf_matches_the_simbody_model) {
  for (const char* preset : {"mammal", "arachnid"}) {
    const model::Morphology morph = model::preset(preset);
    model::WalkerModel m(morph);
    const SimTK::State& s = m.finalize();
    const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(model::toUrdf(morph));
    BOOST_TEST_REQUIRE(u != nullptr);
    // Every moving Simbody body has a URDF link of the same mass (matched by mass-centre
    // station and mass), and the totals agree.
    double urdf_mass = 0;
    for (const auto& [name, link] : u->links_)
      if (link->inertial) urdf_mass += link->inertial->mass;
    BOOST_TEST(std::abs(urdf_mass - m.matter().calcSystemMass(s)) < 1e-12);
    int revolute = 0;
    for (const auto& [name, joint] : u->joints_) revolute += joint->type == urdf::Joint::REVOLUTE;
    BOOST_TEST(revolute == m.jointCount());
    for (const host::ActuatedJoint& j : m.joints()) {
      BOOST_TEST_INFO(preset << " joint " << j.name);
      const auto uj = u->getJoint(j.name);
      BOOST_TEST_REQUIRE(uj != nullptr);
      BOOST_TEST(uj->limits->lower == j.lower);
      BOOST_TEST(uj->limits->upper == j.upper);
      BOOST_TEST(uj->limits->effort == j.torque_limit);
      BOOST_TEST(uj->limits->velocity == j.speed_limit);
      // The child link's mass is the Simbody body's.
      BOOST_TEST(std::abs(u->getLink(uj->child_link_name)->inertial->mass -
                          m.matter().getMobilizedBody(j.body).getBodyMass(s)) < 1e-15);
      // Axis in the parent frame: URDF's axis is in the joint frame, which is the parent
      // frame turned by the joint origin's rotation; Simbody's is its inboard frame's z.
      double x, y, z, w;
      uj->parent_to_joint_origin_transform.rotation.getQuaternion(x, y, z, w);
      const SimTK::Rotation R(SimTK::Quaternion(w, x, y, z));
      const SimTK::Vec3 a_urdf = R * SimTK::Vec3(uj->axis.x, uj->axis.y, uj->axis.z);
      const SimTK::Vec3 a_simbody =
          m.matter().getMobilizedBody(j.body).getDefaultInboardFrame().R().z();
      BOOST_TEST((a_urdf - a_simbody).norm() < 1e-12);
    }
  }
}

// sim::Simulation refuses run options that would never end or fill the memory (the
// bounds of verification/simulation/run_limits.hpp), before it runs anything.
BOOST_AUTO_TEST_CASE(absurd_run_options_are_refused) {
  const model::Morphology m = model::preset("arachnid");
  auto messageFor = [&](const sim::SimOptions& so) -> std::string {
    try {
      sim::Simulation s(m, pdOptions(m.jointCount()), so);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  sim::SimOptions so;
  so.duration = 1e9;
  BOOST_TEST(messageFor(so) == "duration = 1e+09: expected in [1e-3, 1e4] s");
  so.duration = 1e-300;
  BOOST_TEST(messageFor(so) == "duration = 1e-300: expected in [1e-3, 1e4] s");
  so.duration = 1000;
  so.output_interval = 1e-5;
  BOOST_TEST(
      messageFor(so) ==
      "output interval = 1e-05: expected at least duration / 1e7 (at most 1e7 output samples)");
  so.output_interval = 1e-4;  // exactly 1e7 samples: accepted (not run here)
  BOOST_TEST(messageFor(so) == "accepted");
}
