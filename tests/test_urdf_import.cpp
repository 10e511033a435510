// Tests of model/urdf_import*.cpp (walker model import-urdf): robots written here as URDF,
// the export-then-import round trip of both presets (same mass matrix), fixed-joint merging
// against a System built independently with Weld mobilizers, the bad URDFs (by the library
// and through the CLI: status 2, the element named), and a hand-written quadruped
// (tests/data/minipup.urdf) standing under pd.
#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include <walker/controller/gait.hpp>
#include <walker/model/gait_geometry.hpp>
#include <walker/model/simbody/walker_model.hpp>
#include <walker/model/urdf.hpp>
#include <walker/model/urdf_import.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/simulation/controller_file.hpp>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;
using model::Morphology;

namespace {

const std::filesystem::path kTmp =
    std::filesystem::temp_directory_path() / ("walker_test_urdf_import_" + std::to_string(getpid()));

/// Removes the scratch directory when the tests end.
struct Scratch {
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(kTmp, ec);
  }
};

std::string writeFile(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(kTmp);
  const std::filesystem::path p = kTmp / name;
  std::ofstream(p) << text;
  return p.string();
}

model::UrdfImportOptions options(std::vector<std::string> feet, double radius = 0) {
  model::UrdfImportOptions o;
  o.feet = std::move(feet);
  o.foot_radius = radius;
  o.contact = model::preset("arachnid").contact;
  return o;
}

Morphology import(const std::string& urdf, const model::UrdfImportOptions& o) {
  return model::importUrdf(urdf, o, "test").model;
}

std::string inertial(double mass, const std::string& xyz = "0 0 0", const std::string& rpy = "0 0 0",
                     const std::string& moments = "ixx=\"1e-3\" iyy=\"2e-3\" izz=\"1.5e-3\"") {
  return "<inertial><origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/><mass value=\"" +
         std::to_string(mass) + "\"/><inertia " + moments +
         " ixy=\"1e-5\" ixz=\"-2e-5\" iyz=\"3e-5\"/></inertial>";
}

std::string linkXml(const std::string& name, const std::string& inside) {
  return "<link name=\"" + name + "\">" + inside + "</link>\n";
}

std::string jointXml(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& xyz, const std::string& rpy,
                  const std::string& axis, const std::string& limit =
                      "<limit lower=\"-1\" upper=\"1\" effort=\"2\" velocity=\"5\"/>") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/>" +
         (axis.empty() ? "" : "<axis xyz=\"" + axis + "\"/>") + (type == "fixed" ? "" : limit) +
         "</joint>\n";
}

std::string robotXml(const std::string& body) { return "<robot name=\"t\">\n" + body + "</robot>\n"; }

/// Two legs (hip yaw, knee), feet at the shin links' origins (no collision: --foot-radius).
std::string twoLegs() {
  std::string s = linkXml("base", inertial(1.0));
  for (const char* side : {"L", "R"}) {
    const std::string y = std::string(side) == "L" ? "0.1" : "-0.1";
    s += linkXml(std::string(side) + "_thigh", inertial(0.2, "0 0 -0.05"));
    s += linkXml(std::string(side) + "_shin", inertial(0.1, "0 0 0.05"));
    s += jointXml(std::string(side) + "_hip", "revolute", "base", std::string(side) + "_thigh",
               "0 " + y + " -0.02", "0 0 0.3", "0 0 1");
    s += jointXml(std::string(side) + "_knee", "continuous", std::string(side) + "_thigh",
               std::string(side) + "_shin", "0 0 -0.1", "0.2 0 0", "0 1 0",
               "<limit effort=\"2\" velocity=\"5\"/>");
  }
  return robotXml(s);
}

/// Six legs, each a revolute hip and a prismatic extension, the feet spheres on the tips.
std::string sixLegsWithPrismatic() {
  std::string s = linkXml("base", inertial(1.5, "0 0 0", "0 0 0", "ixx=\"5e-3\" iyy=\"8e-3\" izz=\"9e-3\""));
  for (int i = 0; i < 6; ++i) {
    const double a = i * M_PI / 3;
    const std::string n = "leg" + std::to_string(i);
    std::ostringstream xyz;
    xyz << 0.15 * std::cos(a) << " " << 0.15 * std::sin(a) << " 0";
    s += linkXml(n + "_hip", inertial(0.1, "0.03 0 0"));
    s += linkXml(n + "_tip", inertial(0.05, "0 0 -0.04") +
                              "<collision><origin xyz=\"0 0 -0.08\"/><geometry><sphere radius=\"0.015\"/>"
                              "</geometry></collision>");
    s += jointXml(n + "_swing", "revolute", "base", n + "_hip", xyz.str(), "0 0 " + std::to_string(a),
               "0 0 1");
    s += jointXml(n + "_extend", "prismatic", n + "_hip", n + "_tip", "0.06 0 0", "0 0 0", "0 0 -1",
               "<limit lower=\"-0.02\" upper=\"0.05\" effort=\"20\" velocity=\"0.5\"/>");
  }
  return robotXml(s);
}

/// A random State: joint values inside their limits (continuous: any angle), any base pose.
SimTK::State randomState(model::WalkerModel& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  SimTK::State s = m.standingState();
  std::vector<double> q = m.posture();
  for (std::size_t k = 0; k < q.size(); ++k) {
    const auto& j = m.joints()[k];
    q[k] = std::isinf(j.lower) ? 3 * u(rng)
                               : 0.5 * (j.lower + j.upper) + 0.45 * (j.upper - j.lower) * u(rng);
  }
  m.setPose(s, q, 0.3 * u(rng), 0.3 * u(rng), 3 * u(rng), 0.02 * (1 + u(rng)));
  return s;
}

/// max |M_a - M_b| at a random State of a, b in the same generalized coordinates: the base's
/// copied, the joints mapped by name.
double massMatrixGap(model::WalkerModel& a, model::WalkerModel& b, std::mt19937_64& rng) {
  SimTK::State sa = randomState(a, rng);
  SimTK::State sb = b.standingState();
  std::vector<int> ua, ub;
  for (int i = 0; i < 6; ++i) ua.push_back(a.baseU() + i), ub.push_back(b.baseU() + i);
  for (int i = 0; i < 7; ++i)
    sb.updQ()[b.base().getFirstQIndex(sb) + i] = sa.getQ()[a.base().getFirstQIndex(sa) + i];
  for (const host::ActuatedJoint& ja : a.joints()) {
    const auto it = std::find_if(b.joints().begin(), b.joints().end(),
                                 [&](const host::ActuatedJoint& j) { return j.name == ja.name; });
    BOOST_TEST_REQUIRE((it != b.joints().end()), "joint " << ja.name);
    sb.updQ()[it->q] = sa.getQ()[ja.q];
    ua.push_back(ja.u);
    ub.push_back(it->u);
  }
  BOOST_TEST_REQUIRE(a.nu() == b.nu());
  a.system().realize(sa, SimTK::Stage::Position);
  b.system().realize(sb, SimTK::Stage::Position);
  SimTK::Matrix Ma, Mb;
  a.matter().calcM(sa, Ma);
  b.matter().calcM(sb, Mb);
  double gap = 0;
  for (std::size_t i = 0; i < ua.size(); ++i)
    for (std::size_t j = 0; j < ua.size(); ++j)
      gap = std::max(gap, std::abs(Ma(ua[i], ua[j]) - Mb(ub[i], ub[j])));
  return gap;
}

/// The preset written as URDF and read back, with the preset's posture.
Morphology roundTrip(const Morphology& m) {
  std::vector<std::string> feet;
  for (const auto& leg : m.walker().legs) feet.push_back(leg.name + "_tibia");
  model::UrdfImportOptions o = options(feet);
  const auto names = m.jointNames();
  for (std::size_t k = 0; k < names.size(); ++k) o.posture.emplace_back(names[k], m.posture[k]);
  return import(model::toUrdf(m), o);
}

/// The paths of a MorphologyError's issues, one per line, or "<accepted>".
std::string problems(const std::string& urdf, const model::UrdfImportOptions& o) {
  try {
    import(urdf, o);
  } catch (const model::MorphologyError& e) {
    std::string s;
    for (const auto& i : e.issues()) s += i.str() + "\n";
    return s;
  }
  return "<accepted>";
}

/// minipup imported in its standing posture (legs nearly straight, feet under the hip
/// roll axes).
model::UrdfImport minipup() {
  model::UrdfImportOptions o = options({"FL_foot", "FR_foot", "RR_foot", "RL_foot"});
  for (const char* leg : {"FL", "FR", "RL", "RR"}) {
    const double roll = leg[1] == 'L' ? -0.19 : 0.19;
    o.posture.emplace_back(std::string(leg) + "_hip_roll", roll);
    o.posture.emplace_back(std::string(leg) + "_hip_pitch", 0.15);
    o.posture.emplace_back(std::string(leg) + "_knee", -0.3);
  }
  return model::importUrdfFile(std::string(WALKER_SOURCE_DIR) + "/tests/data/minipup.urdf", o);
}

/// Runs the walker CLI; returns its exit status and (in `output`) stdout and stderr.
int runCli(const std::string& args, std::string& output) {
  const std::string cmd = std::string(WALKER_BIN_DIR) + "/walker " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  BOOST_TEST_REQUIRE(p != nullptr);
  char buf[4096];
  output.clear();
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

BOOST_TEST_GLOBAL_FIXTURE(Scratch);

BOOST_AUTO_TEST_CASE(two_legs) {
  const Morphology m = import(twoLegs(), options({"L_shin", "R_shin"}, 0.02));
  BOOST_TEST_REQUIRE(m.isRobot());
  BOOST_TEST(m.jointNames() == (std::vector<std::string>{"L_hip", "L_knee", "R_hip", "R_knee"}),
             boost::test_tools::per_element());
  BOOST_TEST(m.totalMass() == 1.6, boost::test_tools::tolerance(1e-12));
  BOOST_TEST((m.robot().joint(1).type == model::JointType::continuous));
  BOOST_TEST(std::isinf(m.robot().joint(1).spec.lower));
  BOOST_TEST(m.robot().feet[0].radius == 0.02);
  BOOST_TEST(m.posture == std::vector<double>(4, 0.0), boost::test_tools::per_element());
  // The foot (the shin's origin) at q = 0 with the base at the identity: the origins add up,
  // the hip's yaw turns the knee's offset only through its own (zero) x, y.
  model::WalkerModel w(m);
  SimTK::State s = w.finalize();
  w.base().setQToFitTransform(s, SimTK::Transform());
  w.system().realize(s, SimTK::Stage::Position);
  const SimTK::Vec3 p = w.matter().getMobilizedBody(w.feet()[0].body).findStationLocationInGround(
      s, w.feet()[0].centre_B);
  BOOST_TEST((p - SimTK::Vec3(0, 0.1, -0.12)).norm() < 1e-15);
  // The crawl needs three-joint legs: only two joints lead to each foot here.
  try {
    model::gaitGeometry(m);
    BOOST_FAIL("a two-joint leg was accepted for the crawl");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(contains(e.what(), "foot L_shin: its chain to the floating base has only 2 joints"),
               e.what());
  }
}

BOOST_AUTO_TEST_CASE(six_legs_with_a_prismatic_joint) {
  std::vector<std::string> feet;
  for (int i = 0; i < 6; ++i) feet.push_back("leg" + std::to_string(i) + "_tip");
  const Morphology m = import(sixLegsWithPrismatic(), options(feet));
  BOOST_TEST(m.jointCount() == 12);
  BOOST_TEST(m.jointNames()[0] == "leg0_swing");
  BOOST_TEST(m.jointNames()[1] == "leg0_extend");
  BOOST_TEST((m.robot().joint(1).type == model::JointType::prismatic));
  BOOST_TEST(m.footCount() == 6);
  BOOST_TEST(m.robot().feet[2].radius == 0.015);
  // The prismatic joint slides the foot along its axis (-z of the hip frame) by q.
  model::WalkerModel w(m);
  SimTK::State s = w.finalize();
  w.base().setQToFitTransform(s, SimTK::Transform());
  auto foot = [&](double q) {
    s.updQ()[w.joints()[1].q] = q;
    w.system().realize(s, SimTK::Stage::Position);
    return w.matter().getMobilizedBody(w.feet()[0].body).findStationLocationInGround(s, w.feet()[0].centre_B);
  };
  const SimTK::Vec3 d = foot(0.04) - foot(0.0);
  BOOST_TEST((d - SimTK::Vec3(0, 0, -0.04)).norm() < 1e-15);
  BOOST_TEST((foot(0.0) - SimTK::Vec3(0.21, 0, -0.08)).norm() < 1e-15);
  // The file round-trips.
  BOOST_TEST(model::toJson(model::parseMorphology(model::toJson(m), "six")) == model::toJson(m));
}

// Fixed joints merged against an independent System: the same links on Weld mobilizers.
BOOST_AUTO_TEST_CASE(fixed_joints_merge_like_welds) {
  // base -(fixed, turned)- sensor; base -(revolute)- thigh -(fixed)- shin -(revolute)- foot
  // -(fixed)- toe (no inertial, the foot sphere); and a second leg for a second foot.
  struct L {
    const char* name;
    double mass;
    const char* com;
    const char* rpy;
  };
  const std::vector<L> links{{"base", 2.0, "0.01 0 0", "0 0 0"},   {"sensor", 0.3, "0.02 0 -0.01", "0.1 0.2 0.3"},
                             {"thigh", 0.5, "0 0 -0.05", "0 0.3 0"}, {"shin", 0.2, "0 0.01 -0.04", "0.2 0 0.1"},
                             {"foot", 0.1, "0 0 -0.02", "0 0 0"},   {"thigh2", 0.4, "0 0 -0.05", "0 0 0"}};
  struct J {
    const char* name;
    const char* type;
    const char* parent;
    const char* child;
    const char* xyz;
    const char* rpy;
    const char* axis;
  };
  const std::vector<J> joints{{"s", "fixed", "base", "sensor", "0.1 0.05 0.02", "0.3 -0.2 0.5", ""},
                              {"hip", "revolute", "base", "thigh", "0 -0.1 0", "0 0 0.4", "0 1 0"},
                              {"weld", "fixed", "thigh", "shin", "0 0 -0.2", "0.2 0 0", ""},
                              {"knee", "revolute", "shin", "foot", "0 0 -0.15", "0 0 0", "1 0 0"},
                              {"toe_fix", "fixed", "foot", "toe", "0 0.01 -0.05", "0 0 0", ""},
                              {"hip2", "revolute", "base", "thigh2", "0 0.1 0", "0 0 0", "0 1 0"}};
  std::string s;
  for (const L& l : links) s += linkXml(l.name, inertial(l.mass, l.com, l.rpy));
  s += linkXml("toe", "<collision><geometry><sphere radius=\"0.02\"/></geometry></collision>");
  for (const J& j : joints) s += jointXml(j.name, j.type, j.parent, j.child, j.xyz, j.rpy, j.axis);
  const model::UrdfImportOptions o = options({"toe", "thigh2"}, 0.01);
  const Morphology m = import(robotXml(s), o);
  BOOST_TEST(m.robot().bodies.size() == 4u);  // base, thigh, foot, thigh2
  BOOST_TEST(m.totalMass() == 3.5, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(m.robot().feet[0].body == 2);

  // The independent System: one body per link, welded where the URDF is fixed.
  auto vec = [](const char* t) {
    std::istringstream in(t);
    double x, y, z;
    in >> x >> y >> z;
    return SimTK::Vec3(x, y, z);
  };
  auto pose = [&](const char* xyz, const char* rpy) {
    const SimTK::Vec3 a = vec(rpy);
    return SimTK::Transform(SimTK::Rotation(SimTK::BodyRotationSequence, a[2], SimTK::ZAxis, a[1],
                                            SimTK::YAxis, a[0], SimTK::XAxis),
                            vec(xyz));
  };
  SimTK::MultibodySystem sys;
  SimTK::SimbodyMatterSubsystem matter(sys);
  std::map<std::string, SimTK::MobilizedBody> mb;
  auto body = [&](const std::string& name) {
    for (const L& l : links)
      if (l.name == name) {
        // The URDF inertia in the inertial frame, turned into the link frame, about the com.
        const SimTK::Rotation R = pose(l.com, l.rpy).R();
        const SimTK::Mat33 I(1e-3, 1e-5, -2e-5, 1e-5, 2e-3, 3e-5, -2e-5, 3e-5, 1.5e-3);
        const SimTK::Inertia Ic(R * I * ~R);
        return SimTK::Body::Rigid(SimTK::MassProperties(
            l.mass, vec(l.com), Ic.shiftFromMassCenter(-vec(l.com), l.mass)));
      }
    return SimTK::Body::Rigid(SimTK::MassProperties(0, SimTK::Vec3(0), SimTK::Inertia(0)));
  };
  mb["base"] = SimTK::MobilizedBody::Free(matter.Ground(), body("base"));
  for (const J& j : joints) {
    const SimTK::Transform X = pose(j.xyz, j.rpy);
    if (std::string(j.type) == "fixed") {
      mb[j.child] = SimTK::MobilizedBody::Weld(mb[j.parent], X, body(j.child), SimTK::Transform());
    } else {
      const SimTK::Rotation Ra(SimTK::UnitVec3(vec(j.axis)), SimTK::ZAxis);
      mb[j.child] = SimTK::MobilizedBody::Pin(mb[j.parent], X * SimTK::Transform(Ra), body(j.child),
                                              SimTK::Transform(Ra));
    }
  }
  SimTK::State s0 = sys.realizeTopology();
  model::WalkerModel w(m);
  SimTK::State s1 = w.finalize();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  double gap = 0;
  for (int trial = 0; trial < 5; ++trial) {
    SimTK::Quaternion quat(u(rng), u(rng), u(rng), u(rng));
    const SimTK::Transform Xb(SimTK::Rotation(quat), SimTK::Vec3(u(rng), u(rng), u(rng)));
    mb["base"].setQToFitTransform(s0, Xb);
    w.base().setQToFitTransform(s1, Xb);
    std::vector<int> u0 = {0, 1, 2, 3, 4, 5}, u1;
    for (int i = 0; i < 6; ++i) u1.push_back(w.baseU() + i);
    for (const char* name : {"hip", "knee", "hip2"}) {
      const double q = u(rng);
      const char* child = name == std::string("hip") ? "thigh" : name == std::string("knee") ? "foot" : "thigh2";
      mb[child].setOneQ(s0, 0, q);
      const int k = m.jointIndex(name);
      s1.updQ()[w.joints()[k].q] = q;
      u0.push_back(mb[child].getFirstUIndex(s0));
      u1.push_back(w.joints()[k].u);
    }
    sys.realize(s0, SimTK::Stage::Position);
    w.system().realize(s1, SimTK::Stage::Position);
    SimTK::Matrix M0, M1;
    matter.calcM(s0, M0);
    w.matter().calcM(s1, M1);
    for (std::size_t i = 0; i < u0.size(); ++i)
      for (std::size_t j = 0; j < u0.size(); ++j)
        gap = std::max(gap, std::abs(M0(u0[i], u0[j]) - M1(u1[i], u1[j])));
    // The toe (the foot sphere's centre) where the welded System has the toe's origin.
    const SimTK::Vec3 toe0 = mb["toe"].getBodyOriginLocation(s0);
    const SimTK::Vec3 toe1 = w.matter().getMobilizedBody(w.feet()[0].body).findStationLocationInGround(
        s1, w.feet()[0].centre_B);
    BOOST_TEST((toe0 - toe1).norm() < 1e-14);
  }
  BOOST_TEST_MESSAGE("fixed-joint merge vs welds: max mass-matrix difference " << gap);
  BOOST_TEST(gap < 1e-12);
}

// export-urdf then import-urdf of both presets: the same robot (mass matrix at random
// states, standing height), the crawl gait's geometry, and the crawl itself.
BOOST_AUTO_TEST_CASE(presets_round_trip_through_urdf) {
  std::mt19937_64 rng(2024);
  for (const char* name : {"mammal", "arachnid"}) {
    BOOST_TEST_CONTEXT(name) {
      const Morphology walker = model::preset(name);
      const Morphology back = roundTrip(walker);
      model::WalkerModel a(walker), b(back);
      a.finalize();
      b.finalize();
      double gap = 0;
      for (int trial = 0; trial < 10; ++trial) gap = std::max(gap, massMatrixGap(a, b, rng));
      BOOST_TEST_MESSAGE(name << ": export-urdf -> import-urdf, max mass-matrix difference over 10 "
                                 "random states "
                              << gap);
      BOOST_TEST(gap < 1e-10);
      BOOST_TEST(a.totalMass() == b.totalMass(), boost::test_tools::tolerance(1e-14));
      const double za = a.base().getBodyOriginLocation(a.standingState())[2];
      const double zb = b.base().getBodyOriginLocation(b.standingState())[2];
      BOOST_TEST(std::abs(za - zb) < 1e-12);
      // And once more through the imported robot's own export.
      {
        model::UrdfImportOptions o = options({});
        for (const auto& f : back.robot().feet) o.feet.push_back(f.name);
        const auto names = back.jointNames();
        for (std::size_t k = 0; k < names.size(); ++k) o.posture.emplace_back(names[k], back.posture[k]);
        model::WalkerModel c(import(model::toUrdf(back), o));
        c.finalize();
        BOOST_TEST(massMatrixGap(a, c, rng) < 1e-10);
      }

      // The crawl: the same legs, and the same trajectory mapped by joint name.
      const control::GaitGeometry ga = model::gaitGeometry(walker), gb = model::gaitGeometry(back);
      BOOST_TEST_REQUIRE(ga.legs.size() == gb.legs.size());
      for (std::size_t i = 0; i < ga.legs.size(); ++i) {
        BOOST_TEST((ga.legs[i].mount.R - gb.legs[i].mount.R).norm() < 1e-14);
        BOOST_TEST((ga.legs[i].mount.p - gb.legs[i].mount.p).norm() < 1e-14);
        for (int j = 0; j < 3; ++j) {
          BOOST_TEST(ga.legs[i].length[j] == gb.legs[i].length[j], boost::test_tools::tolerance(1e-14));
          BOOST_TEST(ga.legs[i].joint_names[j] == gb.legs[i].joint_names[j]);
        }
      }
      const control::CrawlGait ca(ga), cb(gb);
      Eigen::VectorXd qa(walker.jointCount()), qda(qa.size()), qb(qa.size()), qdb(qa.size());
      double worst = 0;
      for (double t = 0; t < 4; t += 0.05) {
        ca.evaluate(t, qa, qda);
        cb.evaluate(t, qb, qdb);
        for (int k = 0; k < walker.jointCount(); ++k) {
          const int kb = back.jointIndex(walker.jointNames()[k]);
          worst = std::max({worst, std::abs(qa[k] - qb[kb]), std::abs(qda[k] - qdb[kb])});
        }
      }
      BOOST_TEST(worst < 1e-12);
    }
  }
}

// Each bad URDF is refused with its element named; through the CLI, with status 2.
BOOST_AUTO_TEST_CASE(bad_urdfs_name_the_element) {
  const std::string base = linkXml("base", inertial(1.0)) + linkXml("leg", inertial(0.2));
  const std::string good_joint = jointXml("hip", "revolute", "base", "leg", "0 0 0", "0 0 0", "0 1 0");
  struct Case {
    const char* what;
    std::string urdf;
    std::vector<std::string> feet;
    std::string expected;  // in the message
  };
  const std::vector<Case> cases{
      {"unknown foot link", robotXml(base + good_joint), {"lge"}, "--feet \"lge\""},
      {"closed loop", robotXml(base + linkXml("leg2", inertial(0.1)) + good_joint +
                            jointXml("k1", "revolute", "leg", "leg2", "0 0 0", "0 0 0", "0 1 0") +
                            jointXml("k2", "revolute", "base", "leg2", "0 0 0", "0 0 0", "0 1 0")),
       {"leg2"}, "link \"leg2\": found <the child of joints \"k1\", \"k2\">"},
      {"cycle", robotXml(base + linkXml("a", inertial(0.1)) + linkXml("b", inertial(0.1)) + good_joint +
                      jointXml("ab", "revolute", "a", "b", "0 0 0", "0 0 0", "0 1 0") +
                      jointXml("ba", "revolute", "b", "a", "0 0 0", "0 0 0", "0 1 0")),
       {"leg"}, "a closed loop through joints"},
      {"joint without axis", robotXml(base + jointXml("hip", "revolute", "base", "leg", "0 0 0", "0 0 0", "")),
       {"leg"}, "joint \"hip\" <axis>: found <missing>"},
      {"missing inertial", robotXml(linkXml("base", inertial(1.0)) + linkXml("leg", "") + good_joint), {"leg"},
       "link \"leg\": found <no inertial>"},
      {"negative mass", robotXml(linkXml("base", inertial(1.0)) + linkXml("leg", inertial(-0.2)) + good_joint),
       {"leg"}, "link \"leg\" <inertial> <mass value>: found \"-0.200000\", expected a mass >= 0"},
      {"limit without lower", robotXml(base + jointXml("hip", "revolute", "base", "leg", "0 0 0", "0 0 0", "0 1 0",
                                                 "<limit upper=\"1\" effort=\"2\" velocity=\"5\"/>")),
       {"leg"}, "joint \"hip\" <limit lower>: found <missing>"},
      {"inertial without inertia", robotXml(base + linkXml("x", "<inertial><mass value=\"1\"/></inertial>") + good_joint +
                                         jointXml("f", "fixed", "leg", "x", "0 0 0", "0 0 0", "")),
       {"leg"}, "link \"x\" <inertial> <inertia>: found <missing>"},
  };
  for (const Case& c : cases) {
    BOOST_TEST_CONTEXT(c.what) {
      const std::string msg = problems(c.urdf, options(c.feet, 0.01));
      BOOST_TEST(contains(msg, c.expected), msg);
      const std::string file = writeFile(std::string("bad_") + std::to_string(&c - cases.data()) + ".urdf", c.urdf);
      std::string out;
      std::string feet;
      for (const auto& f : c.feet) feet += (feet.empty() ? "" : ",") + f;
      const int status = runCli("model import-urdf " + file + " --feet " + feet +
                                    " --foot-radius 0.01 --out " + (kTmp / "bad.json").string(),
                                out);
      BOOST_TEST(status == 2, out);
      BOOST_TEST(contains(out, c.expected), out);
      BOOST_TEST(!std::filesystem::exists(kTmp / "bad.json"));
    }
  }
  // The same files made good are accepted: the cases fail for their own reason.
  BOOST_TEST(problems(robotXml(base + good_joint), options({"leg"}, 0.01)) == "<accepted>");
}

// A multi-turn drive's revolute joint may turn more than once either way: ANYmal B's and
// C's URDFs (tests/data/anymal_b) limit every joint to ±9.42 rad (3π), which the ±2π of a
// walker's morphology once refused.  Beyond ±4π is refused, naming the bound.
BOOST_AUTO_TEST_CASE(multi_turn_revolute_limits_are_accepted) {
  const std::string base = linkXml("base", inertial(1.0)) + linkXml("leg", inertial(0.2));
  auto hip = [&](const std::string& lower, const std::string& upper) {
    return robotXml(base + jointXml("hip", "revolute", "base", "leg", "0 0 0", "0 0 0", "0 1 0",
                                    "<limit lower=\"" + lower + "\" upper=\"" + upper +
                                        "\" effort=\"80\" velocity=\"15\"/>"));
  };
  const Morphology m = import(hip("-9.42", "9.42"), options({"leg"}, 0.01));
  BOOST_TEST(m.robot().bodies[1].joint.spec.lower == -9.42);
  BOOST_TEST(m.robot().bodies[1].joint.spec.upper == 9.42);
  const std::string msg = problems(hip("-9.42", "13"), options({"leg"}, 0.01));
  BOOST_TEST(contains(msg, "joint \"hip\"/limits/1: found 13"), msg);
  BOOST_TEST(contains(msg, "expected a number in [-12.5664, 12.5664] (rad: 4 pi)"), msg);
}

// A quadruped written by hand in another style (fixed joints, offsets, turned origins,
// meshes): imported and standing under pd for 3 s.
BOOST_AUTO_TEST_CASE(hand_written_quadruped_stands_under_pd) {
  const model::UrdfImport imported = minipup();
  const Morphology& m = imported.model;
  BOOST_TEST(m.jointCount() == 12);
  BOOST_TEST(m.totalMass() == 2.05, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(m.robot().bodies.size() == 13u);  // imu, battery and the feet merged

  host::HostOptions ho;
  ho.law.id = control::LawId::pd;
  ho.law.gains = control::Gains::defaults(m.jointCount());
  sim::SimOptions so;
  so.duration = 3.0;
  so.accuracy = 1e-6;
  sim::Simulation simulation(m, ho, so);
  std::vector<sim::Sample> samples;
  const sim::RunResult r = simulation.run([&](const sim::Sample& s) { samples.push_back(s); });
  BOOST_TEST_REQUIRE(r.finished, r.stop_reason);
  const sim::Sample& first = samples.front();
  const sim::Sample& last = samples.back();
  double sag = 0, tilt = 0;
  for (const auto& s : samples) {
    sag = std::max(sag, first.trunk_pos[2] - s.trunk_pos[2]);
    tilt = std::max({tilt, std::abs(s.trunk_rpy[0]), std::abs(s.trunk_rpy[1])});
  }
  double fz = 0;
  for (std::size_t i = 0; i < 4; ++i) fz += last.foot_force[3 * i + 2];
  const double mg = m.totalMass() * model::kGravity;
  BOOST_TEST_MESSAGE("minipup under pd for 3 s: trunk from " << first.trunk_pos[2] << " m, sank at most "
                                                             << sag * 1000 << " mm, tilted at most "
                                                             << tilt * 180 / M_PI << " deg, feet carry "
                                                             << fz / mg * 100 << "% of m g");
  BOOST_TEST(sag < 0.005);
  BOOST_TEST(tilt < 1.0 * M_PI / 180);
  BOOST_TEST(last.feet_in_contact == 4);
  BOOST_TEST(std::abs(fz - mg) < 0.01 * mg);
  verify::CheckOptions co;
  co.accuracy = so.accuracy;
  const verify::TrialChecks c =
      verify::runChecks(control::lawInfo(ho.law.id), samples, co, false, false);
  BOOST_TEST(c.physics.pass, "energy balance worst " << c.physics.worst << " J, tolerance " << c.physics.tol);

  // Its legs are not the walker's shape (the hip roll is about x, the hip pitch is off
  // its axis): the crawl says so.
  try {
    model::gaitGeometry(m);
    BOOST_FAIL("accepted for the crawl");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(contains(e.what(), "foot FL_foot"), e.what());
    BOOST_TEST(contains(e.what(), "three-joint legs of the walker's shape"), e.what());
  }
}

BOOST_AUTO_TEST_CASE(cli_writes_a_model_every_command_takes, *boost::unit_test::label("slow")) {
  const std::string urdf = writeFile("ara.urdf", model::toUrdf(model::preset("arachnid")));
  const std::string json = (kTmp / "ara.json").string();
  std::string out;
  BOOST_TEST(runCli("model import-urdf " + urdf + " --feet RR_tibia,FR_tibia,FL_tibia,RL_tibia --out " + json +
                        " --posture RR_knee=1.9,FR_knee=1.9,FL_knee=1.9,RL_knee=1.9",
                    out) == 0,
             out);
  BOOST_TEST(contains(out, "4 of 4 feet within 1 mm of the ground"), out);
  BOOST_TEST(runCli("morphology show " + json, out) == 0, out);
  BOOST_TEST(contains(out, "(robot): 4 feet, 14 joints"), out);
  BOOST_TEST(runCli("morphology export-urdf " + json + " " + (kTmp / "again.urdf").string(), out) == 0, out);
  BOOST_TEST(runCli("simulate --morphology " + json + " --duration 0.2", out) == 0, out);
  BOOST_TEST(runCli("model import-urdf " + urdf + " --feet RR_tibia --out " + json + " --posture RR_knee=9", out) == 2,
             out);
  BOOST_TEST(contains(out, "--posture \"RR_knee\""), out);

  // plot: a robot's legs come from its model file (its joints are not <leg>_hip_yaw ...).
  const std::string pup = writeFile("minipup.json", model::toJson(minipup().model));
  const std::string csv = (kTmp / "pup.csv").string(), figs = (kTmp / "figs").string();
  BOOST_TEST(runCli("simulate --morphology " + pup + " --duration 0.1 --out " + csv, out) == 0, out);
  BOOST_TEST(runCli("plot " + csv + " --out " + figs, out) == 2, out);
  BOOST_TEST(contains(out, "--morphology"), out);
  // gnuplot (Debian's gnuplot-nox) is a required package (tools/bootstrap.sh): the figures
  // are drawn, status 0, not just their scripts written (status 1 says gnuplot is missing).
  BOOST_TEST(runCli("plot " + csv + " --out " + figs + " --morphology " + pup, out) == 0, out);
  std::ifstream gp(kTmp / "figs" / "fig03_tracking_rear_right.gp");
  const std::string script((std::istreambuf_iterator<char>(gp)), {});
  BOOST_TEST(contains(script, "RR_hip_roll"), script);  // the rear right leg, rear to front
  BOOST_TEST(std::filesystem::file_size(kTmp / "figs" / "fig03_tracking_rear_right.png") > 0u);
}

// The suite on an imported robot: its stance family drawn around its own posture, inside
// its limits; a robot with one foot is refused.
BOOST_AUTO_TEST_CASE(suite_runs_on_an_imported_robot, *boost::unit_test::label("slow")) {
  const Morphology m = minipup().model;
  const std::string file = writeFile("minipup.json", model::toJson(m));
  nlohmann::json suite = nlohmann::json::parse(verify::loadSuiteText("ci"));
  suite["laws"] = {"eq22"};
  suite["run"]["duration"] = 0.1;
  suite["families"][0]["trials"] = 1;
  suite["families"][1]["trials"] = 1;
  suite["convergence"]["laws"] = nlohmann::json::array();
  suite.erase("experiments");
  suite.erase("maps");
  verify::VerifyOptions o;
  o.suite = writeFile("suite.json", suite.dump());
  o.morphology = file;
  o.threads = 1;
  o.out_dir = (kTmp / "verify").string();
  const verify::Suite effective = verify::effectiveSuite(o);
  BOOST_TEST(effective.morphology == file);
  verify::SplitMix64 rng(7);
  for (const verify::Family& f : effective.families) {
    const verify::InitialState x = verify::drawInitialState(f, m, rng);
    const auto joints = m.joints();
    for (std::size_t k = 0; k < joints.size(); ++k) {
      BOOST_TEST(x.q[k] >= joints[k]->lower);
      BOOST_TEST(x.q[k] <= joints[k]->upper);
      BOOST_TEST(std::abs(x.q[k] - m.posture[k]) <= f.joint_range);
    }
  }
  std::ostringstream out;
  BOOST_TEST(verify::runVerify(o, out) == 0, out.str());
  BOOST_TEST(contains(out.str(), "All gating checks passed."), out.str());

  Morphology one = m;
  one.robot().feet.resize(1);
  o.morphology = writeFile("one_foot.json", model::toJson(one));
  try {
    verify::runVerify(o, out);
    BOOST_FAIL("a one-foot robot was accepted");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(contains(e.what(), "at least two feet"), e.what());
  }
}

namespace {

/// A chain of `links` links (the base and links - 1 on revolute joints), the foot on the
/// last.
std::string chainXml(int links) {
  std::string s = linkXml("l0", inertial(1.0));
  for (int i = 1; i < links; ++i) {
    s += linkXml("l" + std::to_string(i), inertial(0.01));
    s += jointXml("j" + std::to_string(i), "revolute", "l" + std::to_string(i - 1),
                  "l" + std::to_string(i), "0 0 -0.001", "0 0 0", "0 1 0");
  }
  return robotXml(s);
}

/// The content, inode and modification time of a file: equal before and after a command
/// that must not have written it.
std::string fingerprint(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string content((std::istreambuf_iterator<char>(in)), {});
  struct stat st {};
  BOOST_TEST_REQUIRE(::stat(p.c_str(), &st) == 0);
  return std::to_string(std::hash<std::string>()(content)) + ":" + std::to_string(content.size()) +
         ":" + std::to_string(st.st_ino) + ":" + std::to_string(st.st_mtim.tv_sec) + "." +
         std::to_string(st.st_mtim.tv_nsec);
}

}  // namespace

// The URDF is read like every other input: a regular file of at most kMaxUrdfBytes (a FIFO
// is not waited on, /dev/zero not read until memory runs out).
BOOST_AUTO_TEST_CASE(urdf_files_are_bounded_regular_files) {
  const auto o = options({"L_shin", "R_shin"}, 0.02);
  auto errorOf = [&](const std::string& path) -> std::string {
    try {
      model::importUrdfFile(path, o);
    } catch (const model::MorphologyError& e) {
      return e.what();
    }
    return "<accepted>";
  };
  BOOST_TEST(errorOf(writeFile("ok.urdf", twoLegs())) == "<accepted>");
  const std::filesystem::path fifo = kTmp / "fifo.urdf";
  BOOST_TEST_REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  BOOST_TEST(contains(errorOf(fifo.string()), "FIFO"), errorOf(fifo.string()));
  BOOST_TEST(contains(errorOf("/dev/zero"), "not a regular file"), errorOf("/dev/zero"));
  const std::filesystem::path big = kTmp / "big.urdf";
  std::ofstream(big) << twoLegs();
  std::filesystem::resize_file(big, model::kMaxUrdfBytes + 1);  // sparse
  BOOST_TEST(
      contains(errorOf(big.string()),
               "found <a file of 16777217 bytes>, expected a URDF file of at most 16777216 bytes"),
      errorOf(big.string()));
  std::string out;
  BOOST_TEST(runCli("model import-urdf " + fifo.string() + " --feet L_shin --out " +
                        (kTmp / "fifo.json").string(),
                    out) == 2,
             out);
  BOOST_TEST(contains(out, "FIFO"), out);
  BOOST_TEST(
      runCli("model import-urdf /dev/zero --feet L_shin --out " + (kTmp / "zero.json").string(),
             out) == 2,
      out);
  BOOST_TEST(contains(out, "/dev/zero"), out);
}

// TinyXML's parser recurses once per level of nesting: 1e5 levels overflow its stack.  The
// depth is counted before it sees the text, skipping what it does not nest (comments, CDATA,
// quoted attribute values); a processing instruction ends at its first '>', as in TinyXML.
BOOST_AUTO_TEST_CASE(xml_nesting_is_bounded_before_parsing) {
  const auto o = options({"L_shin", "R_shin"}, 0.02);
  const std::string legs = twoLegs();
  const std::size_t end = legs.rfind("</robot>");
  auto withExtra = [&](const std::string& extra) {
    return legs.substr(0, end) + extra + legs.substr(end);
  };
  auto nested = [](int levels) {  // inside <robot>: levels + 1 deep in all
    std::string s;
    for (int i = 0; i < levels; ++i) s += "<g>";
    for (int i = 0; i < levels; ++i) s += "</g>";
    return s;
  };
  BOOST_TEST(problems(withExtra(nested(model::kMaxUrdfDepth - 1)), o) == "<accepted>");
  const std::string deep = problems(withExtra("\n" + nested(model::kMaxUrdfDepth)), o);
  BOOST_TEST(deep ==
                 "line 12: found <elements nested 65 levels deep (level 65 opens on this line)>, "
                 "expected XML elements nested at most 64 levels deep\n",
             deep);
  const std::string crash = problems(withExtra(nested(100000)), o);
  BOOST_TEST(contains(crash, "found <elements nested 100001 levels deep"), crash);
  const std::string lts = problems(std::string(100000, '<') + "robot>", o);
  BOOST_TEST(lts == "<document>: found <empty>, expected a <robot> element\n", lts);
  // Not nesting: comments, CDATA, quoted attribute values, self-closed elements.
  std::string hidden = "<!-- " + nested(100000) + " --><g a=\"" + nested(1000) + "\" b='<g>'>" +
                       "<![CDATA[" + nested(1000) + "]]>";
  for (int i = 0; i < 1000; ++i) hidden += "<g/>";
  BOOST_TEST(problems(withExtra(hidden + "</g>"), o) == "<accepted>");
  // What TinyXML would nest is counted: elements after "<?x >", "<!x >" or "<1 '>".
  for (const char* opener : {"<?x >", "<!x >", "<1 '>"})
    BOOST_TEST(contains(problems(withExtra(opener + nested(100) + "'?>"), o), "levels deep"),
               opener);
  // An XML declaration, whose quoted values TinyXML reads across '>', only before <robot>.
  BOOST_TEST(problems("<?xml version=\"1.0\"?>\n" + legs, o) == "<accepted>");
  const std::string decl = problems(withExtra("<g><?xml version=\"></g>\"?></g>"), o);
  BOOST_TEST(decl ==
                 "line 11: found <an <?xml ...?> declaration inside an element>, expected an XML "
                 "declaration only before the <robot> element\n",
             decl);
}

// At most limits::kMaxBodies links and kMaxJoints joints: a 20000-link chain (which once
// overflowed the stack of the recursive tree walk) is refused at once; 257 are imported.
BOOST_AUTO_TEST_CASE(urdf_models_have_a_size_limit) {
  const auto o = options({"l256"}, 0.02);
  const Morphology m = import(chainXml(model::limits::kMaxBodies), o);
  BOOST_TEST(m.jointCount() == model::limits::kMaxJoints);
  BOOST_TEST(m.robot().feet.front().body == model::limits::kMaxJoints);
  const std::string more = problems(chainXml(model::limits::kMaxBodies + 1), o);
  BOOST_TEST(more ==
                 "<robot>: found <258 links>, expected at most 257 <link> elements\n"
                 "<robot>: found <257 joints>, expected at most 256 <joint> elements\n",
             more);
  const std::string huge = problems(chainXml(20000), options({"l19999"}, 0.02));
  BOOST_TEST(contains(huge, "found <20000 links>"), huge);
}

// Names become CSV columns: link, joint and robot names are safe names.  Invalid UTF-8 is
// refused and quoted without an exception; an existing --out file is left as it was.
BOOST_AUTO_TEST_CASE(urdf_names_are_safe_names) {
  auto renamed = [](std::string urdf, const std::string& from, const std::string& to) {
    for (std::size_t at = urdf.find(from); at != std::string::npos;
         at = urdf.find(from, at + to.size()))
      urdf.replace(at, from.size(), to);
    return urdf;
  };
  const auto o = options({"L_shin", "R_shin"}, 0.02);
  const std::string legs = twoLegs();
  std::string msg = problems(renamed(legs, "\"R_hip\"", "\"R,hip\""), o);
  BOOST_TEST(contains(msg, "joint #3 name: found \"R,hip\", expected a name of 1 to 64 characters"),
             msg);
  msg = problems(renamed(legs, "\"base\"", "\"../base\""), o);
  BOOST_TEST(contains(msg, "link #1 name: found \"../base\", expected a name of"), msg);
  msg = problems(renamed(legs, "<robot name=\"t\">", "<robot name=\"&lt;script&gt;\">"), o);
  BOOST_TEST(msg ==
                 "<robot name>: found \"<script>\", expected a name of 1 to 64 characters from "
                 "A-Z a-z 0-9 _ . - starting with a letter or a digit\n",
             msg);
  auto withName = o;
  withName.name = "a\nb";
  BOOST_TEST(contains(problems(legs, withName), "--name: found \"a\\nb\""));
  const std::string bad = renamed(legs, "L_thigh",
                                  "L_th\xff"
                                  "igh");
  msg = problems(bad, o);
  BOOST_TEST(contains(msg, "link #2 name: found \"L_th\xef\xbf\xbdigh\""), msg);

  // Through the CLI: status 2, the link named, the existing output and the input untouched.
  const std::string urdf = writeFile("utf8.urdf", bad);
  const std::filesystem::path json = kTmp / "existing.json";
  std::ofstream(json) << "{\"an\": \"earlier model\"}\n";
  const std::string before = fingerprint(json), input = fingerprint(urdf);
  std::string out;
  BOOST_TEST(runCli("model import-urdf " + urdf +
                        " --feet L_shin,R_shin --foot-radius 0.02 --out " + json.string(),
                    out) == 2,
             out);
  BOOST_TEST(contains(out, "link #2 name"), out);
  BOOST_TEST(!contains(out, "json.exception"), out);
  BOOST_TEST(fingerprint(json) == before);
  BOOST_TEST(fingerprint(urdf) == input);
  // The good file writes it (the fingerprint sees a write).
  BOOST_TEST(runCli("model import-urdf " + writeFile("good.urdf", legs) +
                        " --feet L_shin,R_shin --foot-radius 0.02 --out " + json.string(),
                    out) == 0,
             out);
  BOOST_TEST(fingerprint(json) != before);
}

// The penetration rule holds for an imported robot too, named by its --feet link: a
// --foot-radius of a micrometre, or a --stiffness of 1 Pa, cannot carry the robot.
BOOST_AUTO_TEST_CASE(imported_feet_must_carry_the_weight) {
  BOOST_TEST(problems(twoLegs(), options({"L_shin", "R_shin"}, 0.02)) == "<accepted>");
  const std::string tiny = problems(twoLegs(), options({"L_shin", "R_shin"}, 1e-6));
  BOOST_TEST(contains(tiny,
                      "--feet \"L_shin\": found 1e-06, expected a foot radius R and a contact "
                      "stiffness E* (/contact/stiffness 1e+06 Pa)"),
             tiny);
  BOOST_TEST(contains(tiny, "--feet \"R_shin\": found 1e-06"), tiny);
  auto soft = options({"L_shin", "R_shin"}, 0.02);
  soft.contact.stiffness = 1;
  const std::string msg = problems(twoLegs(), soft);
  BOOST_TEST(contains(msg,
                      "--feet \"L_shin\": found 0.02, expected a foot radius R and a contact "
                      "stiffness E* (/contact/stiffness 1 Pa)"),
             msg);
  BOOST_TEST(contains(msg, "m g = 1.6 kg x g = 15.696 N"), msg);
}

// The default gains of an imported robot come from its weight and legs (docs/theory.md
// section 4.1): minipup's by the rule, a robot three times heavier three times stiffer and
// damped; the walker keeps the paper's.
BOOST_AUTO_TEST_CASE(default_gains_fit_the_robot, *boost::unit_test::label("slow")) {
  const Morphology m = minipup().model;
  const verify::GainRule g = verify::gainRule(m);
  BOOST_TEST_MESSAGE("minipup's gain rule: m " << g.mass << " kg, " << g.feet << " feet, leg "
                     << g.leg_length << " m and " << g.leg_mass << " kg: K_P " << g.K_P
                     << " N m/rad, K_D " << g.K_D.transpose() << " N m s/rad; inertias "
                     << g.inertia.transpose() << " kg m^2");
  BOOST_TEST(g.mass == 2.05, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(g.feet == 4);
  // Hip roll axis to the foot: 0.03 m sideways to the hip pitch, then thigh and calf
  // (0.08 m each) with the knee at -0.3 rad: a chord of 2 x 0.08 cos(0.15).
  const double chord = 2 * 0.08 * std::cos(0.15);
  BOOST_TEST(g.leg_length == std::sqrt(0.03 * 0.03 + chord * chord), boost::test_tools::tolerance(1e-9));
  BOOST_TEST(g.leg_mass == 0.06 + 0.12 + 0.06 + 0.01, boost::test_tools::tolerance(1e-12));
  const double kp = 2.05 * 9.81 * g.leg_length / (4 * 0.02);
  BOOST_TEST(g.K_P == kp, boost::test_tools::tolerance(1e-12));
  // The knee (about y) moves the calf (0.06 kg at 0.035 m, iyy 4.2e-5) and the foot merged
  // into it (0.01 kg at 0.08 m, iyy 5.76e-7).
  const int knee = m.jointIndex("FL_knee"), pitch = m.jointIndex("FL_hip_pitch");
  const double i_knee = 0.06 * 0.035 * 0.035 + 4.2e-5 + 0.01 * 0.08 * 0.08 + 5.76e-7;
  BOOST_TEST(g.inertia[knee] == i_knee, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(g.inertia[pitch] > g.inertia[knee] + 0.12 * 0.04 * 0.04);
  for (int k = 0; k < m.jointCount(); ++k)
    BOOST_TEST(g.K_D[k] == 2 * std::sqrt(kp * g.inertia[k]), boost::test_tools::tolerance(1e-12));
  const verify::ControllerFile cf = verify::defaultController(m);
  BOOST_TEST(cf.gains.K_P.size() == 12);
  BOOST_TEST(cf.gains.K_P.minCoeff() == cf.gains.K_P.maxCoeff());
  BOOST_TEST(cf.gains.K_P[0] == 40.5);  // 3 significant digits
  BOOST_TEST(cf.gains.K_D[knee] == g.K_D[knee], boost::test_tools::tolerance(5e-3));
  BOOST_TEST(cf.gains.K_j.maxCoeff() == 1e-3);  // the energy-shaping gains stay

  Morphology heavy = m;
  for (model::RobotBody& b : heavy.robot().bodies) {
    b.inertial.mass *= 3;
    for (double* x : {&b.inertial.inertia.ixx, &b.inertial.inertia.iyy, &b.inertial.inertia.izz,
                      &b.inertial.inertia.ixy, &b.inertial.inertia.ixz, &b.inertial.inertia.iyz})
      *x *= 3;
  }
  const verify::GainRule h = verify::gainRule(heavy);
  BOOST_TEST(h.K_P == 3 * g.K_P, boost::test_tools::tolerance(1e-12));
  for (int k = 0; k < m.jointCount(); ++k)
    BOOST_TEST(h.K_D[k] == 3 * g.K_D[k], boost::test_tools::tolerance(1e-12));
  BOOST_TEST(verify::defaultController(heavy).gains.K_P[0] == 121.0);  // 3 x 40.48, rounded

  // Crouched (hip pitch 0.6, knee -1.2), minipup sinks under eq22 at the walker's K_P = 2;
  // at the rule's gains it stands.
  model::UrdfImportOptions o = options({"FL_foot", "FR_foot", "RR_foot", "RL_foot"});
  for (const char* leg : {"FL", "FR", "RL", "RR"}) {
    o.posture.emplace_back(std::string(leg) + "_hip_roll", leg[1] == 'L' ? -0.19 : 0.19);
    o.posture.emplace_back(std::string(leg) + "_hip_pitch", 0.6);
    o.posture.emplace_back(std::string(leg) + "_knee", -1.2);
  }
  const Morphology crouched =
      model::importUrdfFile(std::string(WALKER_SOURCE_DIR) + "/tests/data/minipup.urdf", o).model;
  auto sag = [&](const control::Gains& gains) {
    host::HostOptions ho;
    ho.law.id = control::LawId::eq22;
    ho.law.gains = gains;
    sim::SimOptions so;
    so.duration = 1.5;
    so.accuracy = 1e-6;
    sim::Simulation simulation(crouched, ho, so);
    double z0 = NAN, worst = 0;
    const sim::RunResult r = simulation.run([&](const sim::Sample& s) {
      if (std::isnan(z0)) z0 = s.trunk_pos[2];
      worst = std::max(worst, z0 - s.trunk_pos[2]);
    });
    BOOST_TEST(r.finished, r.stop_reason);
    return worst;
  };
  const double soft = sag(control::Gains::defaults(12)),
               fitted = sag(verify::defaultController(crouched).gains);
  BOOST_TEST_MESSAGE("crouched minipup under eq22 for 1.5 s sinks " << soft * 1000
                     << " mm at K_P 2, " << fitted * 1000 << " mm at the rule's gains");
  BOOST_TEST(soft > 0.004);
  BOOST_TEST(fitted < 0.001);

  // The walker: the paper's K_P = 2, K_D = 0.05, whatever the rule would say.
  for (const std::string& name : model::presetNames()) {
    const Morphology w = model::loadMorphology(name);
    const verify::GainRule r = verify::gainRule(w);
    BOOST_TEST_MESSAGE(name << ": the rule would give K_P " << r.K_P << ", K_D "
                            << r.K_D.minCoeff() << ".." << r.K_D.maxCoeff() << " (m " << r.mass << " kg, leg " << r.leg_length << " m, "
                            << r.leg_mass << " kg)");
    const verify::ControllerFile d = verify::defaultController(w);
    BOOST_TEST(d.gains.K_P.maxCoeff() == 2.0);
    BOOST_TEST(d.gains.K_D.maxCoeff() == 0.05);
  }
}

// Import keeps each link's box, cylinder and sphere (its <collision>, or its <visual> when
// it has none) in its body's frame, through merged fixed links; meshes are counted and
// left out.  The shapes survive the model file and the URDF export.
BOOST_AUTO_TEST_CASE(primitives_are_kept_in_the_body_frames) {
  const std::string geo_box = "<geometry><box size=\"0.3 0.2 0.1\"/></geometry>";
  std::string s = linkXml("base", inertial(1.0) + "<collision><origin xyz=\"0.01 0 0\" rpy=\"0 0 0.5\"/>" +
                                       geo_box + "</collision><visual><geometry><cylinder radius=\"1\" "
                                       "length=\"1\"/></geometry></visual>");
  for (const char* side : {"L", "R"}) {
    const std::string y = std::string(side) == "L" ? "0.1" : "-0.1";
    const std::string thigh_visual =
        std::string(side) == "L"
            ? "<visual><origin xyz=\"0 0 -0.05\"/><geometry><cylinder radius=\"0.01\" length=\"0.1\"/></geometry></visual>"
            : "<visual><geometry><mesh filename=\"thigh.stl\"/></geometry></visual>";
    s += linkXml(std::string(side) + "_thigh", inertial(0.2, "0 0 -0.05") + thigh_visual);
    s += linkXml(std::string(side) + "_shin", inertial(0.1, "0 0 0.05"));
    s += linkXml(std::string(side) + "_toe",
                 "<collision><origin xyz=\"0 0 -0.01\"/><geometry><sphere radius=\"0.02\"/></geometry></collision>");
    s += jointXml(std::string(side) + "_hip", "revolute", "base", std::string(side) + "_thigh",
                  "0 " + y + " -0.02", "0 0 0", "0 1 0");
    s += jointXml(std::string(side) + "_knee", "revolute", std::string(side) + "_thigh",
                  std::string(side) + "_shin", "0 0 -0.1", "0 0 0", "0 1 0");
    s += jointXml(std::string(side) + "_toe_fixed", "fixed", std::string(side) + "_shin",
                  std::string(side) + "_toe", "0 0 -0.1", "0 0.3 0", "");
  }
  const model::UrdfImport imported = model::importUrdf(robotXml(s), options({"L_toe", "R_toe"}, 0.02), "t");
  const model::Robot& r = imported.model.robot();
  const auto& base = r.bodies.at(r.bodyIndex("base")).shapes;
  BOOST_TEST_REQUIRE(base.size() == 1u);  // the collision box, not the visual cylinder
  BOOST_TEST((base[0].kind == model::ShapeKind::box));
  BOOST_TEST(base[0].size[0] == 0.3);
  BOOST_TEST(base[0].size[2] == 0.1);
  BOOST_TEST(base[0].origin.xyz[0] == 0.01, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(base[0].origin.rpy[2] == 0.5, boost::test_tools::tolerance(1e-12));
  const auto& thigh = r.bodies.at(r.bodyIndex("L_thigh")).shapes;
  BOOST_TEST_REQUIRE(thigh.size() == 1u);  // its visual: it has no collision
  BOOST_TEST((thigh[0].kind == model::ShapeKind::cylinder));
  BOOST_TEST(thigh[0].radius == 0.01);
  BOOST_TEST(thigh[0].length == 0.1);
  BOOST_TEST(r.bodies.at(r.bodyIndex("R_thigh")).shapes.empty());  // a mesh
  // The toe's sphere on the shin: the fixed joint's origin (0, 0, -0.1), turned 0.3 about
  // y, then the collision's (0, 0, -0.01) in the toe: (-0.01 sin 0.3, 0, -0.1 - 0.01 cos 0.3).
  const auto& shin = r.bodies.at(r.bodyIndex("L_shin")).shapes;
  BOOST_TEST_REQUIRE(shin.size() == 1u);
  BOOST_TEST((shin[0].kind == model::ShapeKind::sphere));
  BOOST_TEST(shin[0].radius == 0.02);
  BOOST_TEST(shin[0].origin.xyz[0] == -0.01 * std::sin(0.3), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(shin[0].origin.xyz[2] == -0.1 - 0.01 * std::cos(0.3), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(contains(imported.model.description, "4 box, cylinder and sphere shapes kept, 1 meshes left out"),
             imported.model.description);

  // The model file keeps them, and so does the URDF export (as visuals).
  const std::string json = model::toJson(imported.model);
  BOOST_TEST(model::toJson(model::parseMorphology(json, "t")) == json);
  const model::UrdfImport again = model::importUrdf(model::toUrdf(imported.model), options({"L_shin", "R_shin"}), "t2");
  const auto& shin2 = again.model.robot().bodies.at(again.model.robot().bodyIndex("L_shin")).shapes;
  BOOST_TEST_REQUIRE(shin2.size() >= 1u);
  BOOST_TEST(shin2[0].origin.xyz[2] == shin[0].origin.xyz[2], boost::test_tools::tolerance(1e-9));

  // A bad shape in a model file is refused with its path.
  std::string bad = json;
  const std::size_t at = bad.find("\"kind\": \"box\"");
  BOOST_TEST_REQUIRE(at != std::string::npos, json.substr(0, 800));
  bad.replace(at, 13, "\"kind\": \"cone\"");
  try {
    model::parseMorphology(bad, "bad");
    BOOST_FAIL("accepted a cone");
  } catch (const model::MorphologyError& e) {
    BOOST_TEST(contains(e.what(), "/bodies/0/shapes/0/kind"), e.what());
    BOOST_TEST(contains(e.what(), "\"box\", \"cylinder\" or \"sphere\""), e.what());
  }
  std::string negative = json;
  const std::size_t r_at = negative.find("\"radius\": 0.01");
  BOOST_TEST_REQUIRE(r_at != std::string::npos);
  negative.replace(r_at, 14, "\"radius\": -0.01");
  try {
    model::parseMorphology(negative, "negative");
    BOOST_FAIL("accepted a negative radius");
  } catch (const model::MorphologyError& e) {
    BOOST_TEST(contains(e.what(), "shapes/0/radius"), e.what());
  }
}
