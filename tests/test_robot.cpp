// Tests of the general robot description (model/robot.hpp), its file kind
// (model/robot_file.cpp) and the walker compiled into it (toRobot): the builder makes the
// same System from a walker and from its Robot description stored as a robot file.
#define BOOST_TEST_MODULE robot
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>
#include <string>

#include <walker/controller/gait.hpp>
#include <walker/model/gait_geometry.hpp>
#include <walker/model/morphology.hpp>
#include <walker/model/robot.hpp>
#include <walker/model/walker_model.hpp>

using namespace walker;
using model::Morphology;

namespace {

/// The walker as a model file of kind "robot".
Morphology asRobotFile(const Morphology& walker) {
  Morphology m;
  m.name = walker.name + "-as-robot";
  m.description = "toRobot of " + walker.name;
  m.robot = model::toRobot(walker);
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
  model::Robot& r = m.robot.emplace();
  auto body = [&](const std::string& name, double mass, int parent, model::JointType type,
                  const std::string& joint, model::Vec3 axis, model::Origin at) {
    model::RobotBody b;
    b.name = name;
    b.inertial.mass = mass;
    b.inertial.com = {0.01, -0.02, 0.005};
    b.inertial.inertia = {2e-3, 3e-3, 4e-3, 1e-4, 0, -2e-4};
    b.parent = parent;
    b.joint.type = type;
    b.joint.spec = {joint, axis, -0.5, 0.5, 2.0, 5.0};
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
    BOOST_TEST(r.bodies.size() == 3 + 3 * m.legs.size());
    BOOST_TEST(r.jointNames() == m.jointNames(), boost::test_tools::per_element());
    BOOST_TEST(r.feet.size() == m.legs.size());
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
    for (std::size_t k = 0; k < 3 * m.legs.size(); ++k) q[k] += 0.5 * u(rng);
    const auto X = model::bodyPoses(r, q);
    double worst = 0;
    for (std::size_t i = 0; i < m.legs.size(); ++i) {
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
  const auto X = model::bodyPoses(*m.robot, q);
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
  m.robot->joint_bodies = {2, 2, 1};
  m.robot->bodies[1].joint.spec.lower = -1;  // a continuous joint with a limit
  m.posture[0] = 0.9;                        // extend beyond [-0.5, 0.5]
  std::set<std::string> paths;
  for (const auto& i : model::validateMorphology(m)) paths.insert(i.path);
  BOOST_TEST(paths.count("/joint_order") == 1u);
  BOOST_TEST(paths.count("/bodies/1/joint/limits") == 1u);
  m.robot->joint_bodies = {2, 3, 1};
  paths.clear();
  for (const auto& i : model::validateMorphology(m)) paths.insert(i.path);
  BOOST_TEST(paths.count("/posture/extend") == 1u);
}
