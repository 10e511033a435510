// Tests of the general robot description (model/robot.hpp), its file kind
// (model/robot_file.cpp) and the walker compiled into it (toRobot): the builder makes the
// same System from a walker and from its Robot description stored as a robot file.  A robot
// file is held to the morphology's rules: safe names, the same ranges, the model size limit,
// the foot penetration rule.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>

#include <walker/controller/gait.hpp>
#include <walker/model/gait_geometry.hpp>
#include <walker/model/morphology.hpp>
#include <walker/model/robot.hpp>
#include <walker/model/simbody/walker_model.hpp>

using namespace walker;
using model::Morphology;

namespace {

/// The walker as a model file of kind "robot".
Morphology asRobotFile(const Morphology& walker) {
  Morphology m;
  m.name = walker.name + "-as-robot";
  m.description = "toRobot of " + walker.name;
  m.body = model::toRobot(walker);
  m.posture = walker.posture;
  m.contact = walker.contact;
  m.ground = walker.ground;
  return m;
}

/// A small robot in code: a base, a continuous wheel-like joint, a prismatic leg and a
/// revolute foot link, with turned joint frames.
Morphology smallRobot() {
  Morphology m;
  m.name = "small";
  model::Robot& r = m.body.emplace<model::Robot>();
  auto body = [&](const std::string& name, double mass, int parent, model::JointType type,
                  const std::string& joint, model::Vec3 axis, model::Origin at) {
    model::RobotBody b;
    b.name = name;
    b.inertial.mass = mass;
    b.inertial.com = {0.01, -0.02, 0.005};
    b.inertial.inertia = {2e-3, 3e-3, 4e-3, 1e-4, 0, -2e-4};
    b.parent = parent;
    b.joint.type = type;
    b.joint.spec.name = joint;
    b.joint.spec.axis = axis;
    b.joint.spec.lower = -0.5;
    b.joint.spec.upper = 0.5;
    b.joint.spec.torque_limit = 2.0;
    b.joint.spec.speed_limit = 5.0;
    if (type == model::JointType::continuous)
      b.joint.spec.lower = -INFINITY, b.joint.spec.upper = INFINITY;
    b.joint.parent_frame = at;
    r.bodies.push_back(b);
  };
  body("base", 2.0, -1, model::JointType::revolute, "", {0, 0, 1}, {});
  body("wheel", 0.3, 0, model::JointType::continuous, "spin", {0, 1, 0},
       {{0.1, 0.05, -0.02}, {0.3, -0.2, 0.7}});
  body("slide", 0.4, 0, model::JointType::prismatic, "extend", {0, 0, 1},
       {{-0.1, 0, -0.05}, {0, 0.1, 0}});
  body("foot", 0.2, 2, model::JointType::revolute, "ankle", {1, 0, 0},
       {{0, 0, -0.15}, {0, 0, 1.2}});
  r.joint_bodies = {2, 3, 1};  // extend, ankle, spin
  r.feet = {{"sole", 3, {0.02, 0, -0.03}, 0.015}, {"rim", 1, {0, 0, -0.05}, 0.05}};
  m.posture = {0.1, -0.2, 3.0};
  m.contact = model::preset("arachnid").contact;
  return m;
}

/// max |M_a - M_b| over the entries.
double massMatrixDifference(model::WalkerModel& a, const SimTK::State& sa, model::WalkerModel& b,
                            const SimTK::State& sb) {
  SimTK::Matrix Ma, Mb;
  a.matter().calcM(sa, Ma);
  b.matter().calcM(sb, Mb);
  double d = 0;
  for (int r = 0; r < Ma.nrow(); ++r)
    for (int c = 0; c < Ma.ncol(); ++c) d = std::max(d, std::abs(Ma(r, c) - Mb(r, c)));
  return d;
}

}  // namespace

BOOST_AUTO_TEST_CASE(walker_compiles_to_its_robot_description) {
  for (const char* name : {"mammal", "arachnid"}) {
    const Morphology m = model::preset(name);
    const model::Robot r = model::toRobot(m);
    BOOST_TEST(r.bodies.size() == 3 + 3 * m.walker().legs.size());
    BOOST_TEST(r.jointNames() == m.jointNames(), boost::test_tools::per_element());
    BOOST_TEST(r.feet.size() == m.walker().legs.size());
    BOOST_TEST(r.totalMass() == m.totalMass(), boost::test_tools::tolerance(1e-14));
    for (std::size_t i = 1; i < r.bodies.size(); ++i)
      BOOST_TEST(r.bodies[i].parent < static_cast<int>(i));
  }
}

// toRobot against model/gait_geometry.cpp's own reading of the morphology's conventions
// (which test_gait checks against an independent chain): the feet at random leg angles.
BOOST_AUTO_TEST_CASE(walker_description_puts_the_feet_where_the_morphology_says) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const char* name : {"mammal", "arachnid"}) {
    const Morphology m = model::preset(name);
    const model::Robot r = model::toRobot(m);
    const control::GaitGeometry g = model::gaitGeometry(m);
    std::vector<double> q = m.posture;
    for (std::size_t k = 0; k < 3 * m.walker().legs.size(); ++k) q[k] += 0.5 * u(rng);
    const auto X = model::bodyPoses(r, q);
    double worst = 0;
    for (std::size_t i = 0; i < m.walker().legs.size(); ++i) {
      const model::RobotFoot& f = r.feet[i];
      const Eigen::Vector3d p = X[f.body] * Eigen::Vector3d(f.centre[0], f.centre[1], f.centre[2]);
      const Eigen::Vector3d expected =
          control::footInBody(g, static_cast<int>(i), Eigen::Map<const Eigen::VectorXd>(q.data(), q.size()));
      worst = std::max(worst, (p - expected).norm());
    }
    BOOST_TEST(worst < 1e-15, name << ": " << worst);
  }
}

// The same System from the walker and from its description read back from a robot file:
// the mass matrix, the feet and the standing state agree exactly.
BOOST_AUTO_TEST_CASE(robot_file_of_a_walker_builds_the_same_system) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const char* name : {"mammal", "arachnid"}) {
    const Morphology walker = model::preset(name);
    const Morphology robot = model::parseMorphology(model::toJson(asRobotFile(walker)), name);
    BOOST_TEST_REQUIRE(robot.isRobot());
    model::WalkerModel a(walker), b(robot);
    a.finalize();
    b.finalize();
    BOOST_TEST_REQUIRE(a.system().getMatterSubsystem().getNumBodies() ==
                       b.system().getMatterSubsystem().getNumBodies());
    BOOST_TEST(a.staticPenetration() == b.staticPenetration());
    SimTK::State sa = a.standingState(), sb = b.standingState();
    BOOST_TEST((sa.getQ() - sb.getQ()).normInf() == 0.0);
    for (int trial = 0; trial < 3; ++trial) {
      for (int i = 0; i < sa.getNQ(); ++i) sa.updQ()[i] = sb.updQ()[i] = u(rng);
      a.system().realize(sa, SimTK::Stage::Position);
      b.system().realize(sb, SimTK::Stage::Position);
      BOOST_TEST(massMatrixDifference(a, sa, b, sb) == 0.0);
    }
  }
}

BOOST_AUTO_TEST_CASE(robot_file_round_trips) {
  const Morphology m = smallRobot();
  BOOST_TEST_REQUIRE(model::validateMorphology(m).empty());
  const std::string text = model::toJson(m);
  const Morphology back = model::parseMorphology(text, "small");
  BOOST_TEST(model::toJson(back) == text);
  BOOST_TEST(back.jointNames() == (std::vector<std::string>{"extend", "ankle", "spin"}),
             boost::test_tools::per_element());
  BOOST_TEST(back.footCount() == 2);
  BOOST_TEST(std::isinf(back.joints()[2]->lower));
}

// A joint's "stop" in a robot file reaches the Simbody system's joint (the host's input);
// a joint without one keeps the defaults; a bad value is named by its path.
BOOST_AUTO_TEST_CASE(robot_file_joint_stops_reach_the_system) {
  Morphology m = smallRobot();
  m.robot().bodies[3].joint.spec.stop_stiffness = 40.0;
  m.robot().bodies[3].joint.spec.stop_dissipation = 0.1;
  const Morphology back = model::parseMorphology(model::toJson(m), "stops");
  model::WalkerModel w(back);
  w.finalize();
  BOOST_TEST(w.joints()[1].name == "ankle");
  BOOST_TEST(w.joints()[1].stop_stiffness.value_or(0) == 40.0);
  BOOST_TEST(w.joints()[1].stop_dissipation == 0.1);
  BOOST_TEST(!w.joints()[0].stop_stiffness.has_value());
  BOOST_TEST(w.joints()[0].stop_dissipation == walker::kStopDissipation);

  m.robot().bodies[3].joint.spec.stop_stiffness = -40.0;
  try {
    model::parseMorphology(model::toJson(m), "bad stop");
    BOOST_FAIL("accepted");
  } catch (const model::MorphologyError& e) {
    BOOST_TEST_REQUIRE(e.issues().size() == 1u, e.what());
    BOOST_TEST(e.issues()[0].path == "/bodies/3/joint/stop/stiffness", e.what());
  }
}

// Forward kinematics of the description against Simbody's, prismatic and continuous joints
// and turned joint frames included.
BOOST_AUTO_TEST_CASE(body_poses_match_simbody) {
  const Morphology m = smallRobot();
  model::WalkerModel w(m);
  SimTK::State s = w.finalize();
  const std::vector<double> q{0.07, -0.3, 2.1};
  for (int k = 0; k < 3; ++k) s.updQ()[w.joints()[k].q] = q[k];
  w.base().setQToFitTransform(s, SimTK::Transform());
  w.system().realize(s, SimTK::Stage::Position);
  const auto X = model::bodyPoses(m.robot(), q);
  for (std::size_t i = 0; i < X.size(); ++i) {
    const SimTK::Transform& Xs =
        w.matter().getMobilizedBody(SimTK::MobilizedBodyIndex(i + 1)).getBodyTransform(s);
    for (int r = 0; r < 3; ++r) {
      BOOST_TEST(std::abs(X[i].translation()[r] - Xs.p()[r]) < 1e-14);
      for (int c = 0; c < 3; ++c) BOOST_TEST(std::abs(X[i].linear()(r, c) - Xs.R()[r][c]) < 1e-14);
    }
  }
  // The slider moves along its axis (z of its joint frame, turned by roll 0.1 about x).
  BOOST_TEST(w.joints()[0].name == "extend");
}

BOOST_AUTO_TEST_CASE(rpy_round_trips) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 100; ++i) {
    const model::Vec3 rpy{u(rng), u(rng) / 2.5, u(rng)};
    const Eigen::Matrix3d R = model::rotation(rpy);
    BOOST_TEST((model::rotation(model::rpyOf(R)) - R).norm() < 1e-14);
  }
}

// Every problem of a robot file is named by its JSON path.
BOOST_AUTO_TEST_CASE(robot_file_problems_name_their_path) {
  std::string text = model::toJson(smallRobot());
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    BOOST_TEST_REQUIRE(at != std::string::npos, from);
    text.replace(at, from.size(), to);
  };
  replace("\"parent\": \"slide\"", "\"parent\": \"nowhere\"");
  replace("\"type\": \"continuous\"", "\"type\": \"ball\"");
  replace("\"radius\": 0.015", "\"radius\": -1");
  replace("\"mass\": 0.3", "\"mass\": -0.3");
  try {
    model::parseMorphology(text, "bad");
    BOOST_FAIL("accepted");
  } catch (const model::MorphologyError& e) {
    std::set<std::string> paths;
    for (const auto& i : e.issues()) paths.insert(i.path);
    for (const char* p : {"/bodies/3/joint/parent", "/bodies/1/joint/type", "/feet/0/radius",
                          "/bodies/1/mass"})
      BOOST_TEST(paths.count(p) == 1u, p << " in: " << e.what());
  }
  // A correct file passes (the test above can fail for the right reason only).
  BOOST_CHECK_NO_THROW(model::parseMorphology(model::toJson(smallRobot()), "good"));
}

BOOST_AUTO_TEST_CASE(code_built_robot_is_checked) {
  Morphology m = smallRobot();
  m.robot().joint_bodies = {2, 2, 1};
  m.robot().bodies[1].joint.spec.lower = -1;  // a continuous joint with a limit
  m.posture[0] = 0.9;                        // extend beyond [-0.5, 0.5]
  std::set<std::string> paths;
  for (const auto& i : model::validateMorphology(m)) paths.insert(i.path);
  BOOST_TEST(paths.count("/joint_order") == 1u);
  BOOST_TEST(paths.count("/bodies/1/joint/limits") == 1u);
  m.robot().joint_bodies = {2, 3, 1};
  paths.clear();
  for (const auto& i : model::validateMorphology(m)) paths.insert(i.path);
  BOOST_TEST(paths.count("/posture/extend") == 1u);
}

namespace {

/// The problems of m by path (validateMorphology, and the loader on its JSON text).
std::map<std::string, std::string> problems(const Morphology& m) {
  std::map<std::string, std::string> byPath;
  for (const auto& i : model::validateMorphology(m)) byPath[i.path] = i.str();
  try {
    model::parseMorphology(model::toJson(m), "file");
    BOOST_TEST(byPath.empty(), "the loader accepted what validateMorphology refused");
  } catch (const model::MorphologyError& e) {
    std::map<std::string, std::string> loaded;
    for (const auto& i : e.issues()) loaded[i.path] = i.str();
    BOOST_TEST(loaded.size() == byPath.size(), e.what());
    for (const auto& [path, text] : byPath) BOOST_TEST(loaded.count(path) == 1u, path);
  }
  return byPath;
}

std::string listed(const std::map<std::string, std::string>& p) {
  std::string s;
  for (const auto& [path, text] : p) s += "\n  " + text;
  return s;
}

/// Hertz: the static penetration of a sphere of radius R under F on a plane, modulus E.
double hertz(double F, double R, double E) {
  return std::pow(3 * F / (4 * E * std::sqrt(R)), 2.0 / 3.0);
}

}  // namespace

// Names become CSV columns (simulate's header), file names and plot labels: a robot's, its
// bodies', joints' and feet's names are safe names, as a morphology's are.
BOOST_AUTO_TEST_CASE(robot_file_names_are_safe_names) {
  const std::vector<std::pair<std::string, std::string>> bad{{"r,1", "/name"},
                                                             {"a\nb", "/bodies/1/name"},
                                                             {"../x", "/bodies/2/joint/name"},
                                                             {"<script>", "/feet/0/name"},
                                                             {"k\x01", "/bodies/3/joint/name"},
                                                             {"q\"uote", "/bodies/0/name"}};
  for (const auto& [name, path] : bad) {
    Morphology m = smallRobot();
    model::Robot& r = m.robot();
    if (path == "/name") m.name = name;
    if (path == "/bodies/1/name") r.bodies[1].name = name;
    if (path == "/bodies/0/name") r.bodies[0].name = name;
    if (path == "/bodies/2/joint/name") r.bodies[2].joint.spec.name = name;
    if (path == "/bodies/3/joint/name") r.bodies[3].joint.spec.name = name;
    if (path == "/feet/0/name") r.feet[0].name = name;
    const auto p = problems(m);
    BOOST_TEST(p.size() == 1u, name << ":" << listed(p));
    BOOST_TEST_REQUIRE(p.count(path) == 1u, name << ":" << listed(p));
    BOOST_TEST(p.at(path).find("a name of 1 to 64 characters") != std::string::npos, p.at(path));
  }
  // Invalid UTF-8 in a name built in code: refused, and quoted without throwing.
  Morphology m = smallRobot();
  m.robot().bodies[1].name = "caf\xe9";
  const auto issues = model::validateMorphology(m);
  BOOST_TEST_REQUIRE(issues.size() == 1u);
  BOOST_TEST(issues[0].path == "/bodies/1/name");
  m = smallRobot();
  m.description = "bad \xff text";
  BOOST_TEST_REQUIRE(model::validateMorphology(m).size() == 1u);
  BOOST_TEST(model::validateMorphology(m)[0].path == "/description");
}

// The ranges of morphology_read.cpp apply: coordinates within ±10 m, angles (rpy) within ±2π,
// revolute limits within ±4π (multi-turn drives), a prismatic joint's travel within ±10 m,
// masses, inertias, the ground height, the foot centre and radius.
BOOST_AUTO_TEST_CASE(robot_file_values_lie_in_the_morphology_ranges) {
  struct Case {
    std::function<void(model::Robot&, Morphology&)> edit;
    std::string path, expected;
  };
  const std::vector<Case> cases{
      {[](model::Robot& r, Morphology&) { r.bodies[1].joint.parent_frame.xyz[0] = 1e308; },
       "/bodies/1/joint/origin/xyz/0", "a number in [-10, 10] (m)"},
      {[](model::Robot& r, Morphology&) { r.bodies[2].joint.parent_frame.xyz[2] = -11; },
       "/bodies/2/joint/origin/xyz/2", "a number in [-10, 10] (m)"},
      {[](model::Robot& r, Morphology&) { r.bodies[1].joint.parent_frame.rpy[2] = 7; },
       "/bodies/1/joint/origin/rpy/2", "a number in [-6.28319, 6.28319] (rad: 2 pi)"},
      {[](model::Robot& r, Morphology&) { r.bodies[3].joint.child_frame.xyz[1] = 11; },
       "/bodies/3/joint/child_origin/xyz/1", "a number in [-10, 10] (m)"},
      {[](model::Robot& r, Morphology&) { r.bodies[3].joint.spec.upper = 13; },
       "/bodies/3/joint/limits/1", "a number in [-12.5664, 12.5664] (rad: 4 pi)"},
      {[](model::Robot& r, Morphology&) { r.bodies[2].joint.spec.lower = -11; },
       "/bodies/2/joint/limits/0", "a number in [-10, 10] (m: a prismatic joint's travel)"},
      {[](model::Robot& r, Morphology&) { r.bodies[1].inertial.mass = 1001; }, "/bodies/1/mass",
       "a number in (0, 1000] (kg per body)"},
      {[](model::Robot& r, Morphology&) { r.bodies[0].inertial.com[1] = 10.5; }, "/bodies/0/com/1",
       "a number in [-10, 10] (m)"},
      {[](model::Robot& r, Morphology&) { r.feet[1].centre[0] = 1e300; }, "/feet/1/centre/0",
       "a number in [-10, 10] (m)"},
      {[](model::Robot& r, Morphology&) { r.feet[1].radius = 11; }, "/feet/1/radius",
       "a number in (0, 10] (m)"},
      {[](model::Robot&, Morphology& m) { m.ground.height = 1e4; }, "/ground/height",
       "a number in [-1000, 1000] (m)"},
  };
  for (const Case& c : cases) {
    Morphology m = smallRobot();
    c.edit(m.robot(), m);
    const auto p = problems(m);
    BOOST_TEST(p.size() == 1u, c.path << ":" << listed(p));
    BOOST_TEST_REQUIRE(p.count(c.path) == 1u, c.path << ":" << listed(p));
    BOOST_TEST(p.at(c.path).find("expected " + c.expected) != std::string::npos, p.at(c.path));
  }
}

// The whole weight on one foot must press it in by less than half its radius (Hertz):
// a tiny radius or a soft contact is refused, naming the foot, the stiffness, the
// penetration and the bound; the presets pass with a margin of 2.
BOOST_AUTO_TEST_CASE(feet_must_carry_the_weight_within_hertz) {
  for (const std::string& name : model::presetNames()) {
    const Morphology w = model::preset(name);
    const double ratio =
        hertz(w.totalMass() * kGravity, w.walker().foot_radius, w.contact.stiffness) / w.walker().foot_radius;
    BOOST_TEST(ratio < 0.25, name << ": d/R = " << ratio);
    BOOST_TEST(model::validateMorphology(asRobotFile(w)).empty());
  }
  Morphology m = smallRobot();
  const double weight = m.totalMass() * kGravity;
  const double R = m.robot().feet[0].radius;
  // The stiffness for which d = 0.5 R exactly, and a little either side of it.
  const double E = 3 * weight / (4 * std::sqrt(R) * std::pow(0.5 * R, 1.5));
  // The larger foot (radius 0.05) holds at any of these stiffnesses.
  BOOST_TEST_REQUIRE(hertz(weight, m.robot().feet[1].radius, E) < 0.25 * m.robot().feet[1].radius);
  m.contact.stiffness = E * 1.001;
  BOOST_TEST(problems(m).empty(), listed(problems(m)));
  m.contact.stiffness = E * 0.999;
  auto p = problems(m);
  BOOST_TEST_REQUIRE(p.size() == 1u, listed(p));
  BOOST_TEST_REQUIRE(p.count("/feet/0/radius") == 1u, listed(p));
  const std::string msg = p.at("/feet/0/radius");
  for (const std::string& part : {std::string("found 0.015,"), std::string("/contact/stiffness"),
                                  std::string("0.5 R = 0.0075 m"), std::string("= 0.0075")})
    BOOST_TEST(msg.find(part) != std::string::npos, part << " in " << msg);
  // A radius of a micrometre, a stiffness of 1 Pa.
  m = smallRobot();
  m.robot().feet[0].radius = 1e-6;
  p = problems(m);
  BOOST_TEST(p.size() == 1u, listed(p));
  BOOST_TEST(p.count("/feet/0/radius") == 1u, listed(p));
  m = smallRobot();
  m.contact.stiffness = 1;
  p = problems(m);
  BOOST_TEST(p.size() == 2u, listed(p));
  BOOST_TEST(p.count("/feet/1/radius") == 1u, listed(p));
  // The walker's own foot radius too.
  Morphology w = model::preset("arachnid");
  w.walker().foot_radius = 1e-5;
  const auto issues = model::validateMorphology(w);
  BOOST_TEST_REQUIRE(issues.size() == 1u);
  BOOST_TEST(issues[0].path == "/foot/radius", issues[0].str());
  BOOST_TEST(issues[0].str().find("Hertz") != std::string::npos, issues[0].str());
}

// At most limits::kMaxBodies bodies: refused before the bodies are read (each looks its
// parent up among those before it).
BOOST_AUTO_TEST_CASE(robot_files_have_a_size_limit) {
  auto chain = [](int bodies) {
    Morphology m = smallRobot();
    model::Robot& r = m.robot();
    r.bodies.resize(1);
    r.joint_bodies.clear();
    m.posture.clear();
    for (int i = 1; i < bodies; ++i) {
      model::RobotBody b = smallRobot().robot().bodies[3];
      b.name = "b" + std::to_string(i);
      b.joint.spec.name = "j" + std::to_string(i);
      b.parent = i - 1;
      b.inertial.mass = 0.01;
      r.bodies.push_back(b);
      r.joint_bodies.push_back(i);
      m.posture.push_back(0);
    }
    r.feet = {{"sole", bodies - 1, {0, 0, 0}, 0.015}};
    return m;
  };
  BOOST_TEST(problems(chain(model::limits::kMaxBodies)).empty());
  const Morphology big = chain(model::limits::kMaxBodies + 1);
  const auto p = problems(big);
  BOOST_TEST_REQUIRE(p.count("/bodies") == 1u, listed(p));
  BOOST_TEST(p.at("/bodies").find("at most 257 bodies (256 joints)") != std::string::npos,
             p.at("/bodies"));
  // And as many feet (each is a column triple of the CSV).
  Morphology feet = chain(3);
  feet.robot().feet.assign(model::limits::kMaxBodies + 1, feet.robot().feet.front());
  for (std::size_t i = 0; i < feet.robot().feet.size(); ++i)
    feet.robot().feet[i].name = "f" + std::to_string(i);
  const auto f = problems(feet);
  BOOST_TEST_REQUIRE(f.count("/feet") == 1u, listed(f));
  BOOST_TEST(f.at("/feet").find("at most 257 feet") != std::string::npos, f.at("/feet"));
}
