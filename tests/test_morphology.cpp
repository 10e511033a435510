// Tests of model/morphology: the presets, every validation rule and its message, the
// JSON round trip and file loading.  Expected values are written out by hand or
// computed here independently (forward kinematics, box / cylinder inertias).
#include <boost/test/unit_test.hpp>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <walker/model/morphology.hpp>

#include <sys/stat.h>

using namespace walker::model;
using Json = nlohmann::ordered_json;

namespace {

const std::vector<std::string> kPresets{"mammal", "arachnid"};

const std::vector<std::string> kPaperJointNames{
    "RR_hip_yaw",   "RR_hip_pitch", "RR_knee",      "FR_hip_yaw", "FR_hip_pitch",
    "FR_knee",      "FL_hip_yaw",   "FL_hip_pitch", "FL_knee",    "RL_hip_yaw",
    "RL_hip_pitch", "RL_knee",      "trunk_rear",   "trunk_front"};

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  BOOST_REQUIRE_MESSAGE(in, "cannot open " << path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string shippedPresetPath(const std::string& name) {
  return std::string(WALKER_SOURCE_DIR) + "/model/presets/" + name + ".json";
}

// ---- bitwise comparison of two morphologies, field by field --------------------

bool sameBits(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

#define CHECK_BITS(a, b) BOOST_TEST(sameBits(a, b), #a " = " << (a) << " vs " << (b))

void checkSame(const Vec3& a, const Vec3& b) {
  for (int i = 0; i < 3; ++i) CHECK_BITS(a[i], b[i]);
}
void checkSame(const BodySpec& a, const BodySpec& b) {
  CHECK_BITS(a.mass, b.mass);
  checkSame(a.com, b.com);
  CHECK_BITS(a.inertia.ixx, b.inertia.ixx);
  CHECK_BITS(a.inertia.iyy, b.inertia.iyy);
  CHECK_BITS(a.inertia.izz, b.inertia.izz);
  CHECK_BITS(a.inertia.ixy, b.inertia.ixy);
  CHECK_BITS(a.inertia.ixz, b.inertia.ixz);
  CHECK_BITS(a.inertia.iyz, b.inertia.iyz);
}
void checkSame(const JointSpec& a, const JointSpec& b) {
  BOOST_TEST(a.name == b.name);
  checkSame(a.axis, b.axis);
  CHECK_BITS(a.lower, b.lower);
  CHECK_BITS(a.upper, b.upper);
  CHECK_BITS(a.torque_limit, b.torque_limit);
  CHECK_BITS(a.speed_limit, b.speed_limit);
}

/// Everything but name, description and posture.
void checkSameBody(const Morphology& a, const Morphology& b) {
  BOOST_TEST(a.schema_version == b.schema_version);
  for (int s = 0; s < 3; ++s) {
    BOOST_TEST_CONTEXT("segment " << s) {
      BOOST_TEST(a.walker().segments[s].name == b.walker().segments[s].name);
      checkSame(a.walker().segments[s].size, b.walker().segments[s].size);
      checkSame(a.walker().segments[s].body, b.walker().segments[s].body);
    }
  }
  for (int k = 0; k < 2; ++k) {
    BOOST_TEST_CONTEXT("trunk joint " << k) {
      checkSame(a.walker().trunk_joints[k].joint, b.walker().trunk_joints[k].joint);
      BOOST_TEST(a.walker().trunk_joints[k].child == b.walker().trunk_joints[k].child);
      checkSame(a.walker().trunk_joints[k].parent_point, b.walker().trunk_joints[k].parent_point);
      checkSame(a.walker().trunk_joints[k].child_point, b.walker().trunk_joints[k].child_point);
    }
  }
  BOOST_REQUIRE_EQUAL(a.walker().legs.size(), b.walker().legs.size());
  for (std::size_t i = 0; i < a.walker().legs.size(); ++i) {
    BOOST_TEST_CONTEXT("leg " << i) {
      const Leg &x = a.walker().legs[i], &y = b.walker().legs[i];
      BOOST_TEST(x.name == y.name);
      BOOST_TEST(x.segment == y.segment);
      checkSame(x.mount_position, y.mount_position);
      CHECK_BITS(x.mount_yaw, y.mount_yaw);
      for (int k = 0; k < 3; ++k) {
        checkSame(x.joints[k], y.joints[k]);
        CHECK_BITS(x.links[k].length, y.links[k].length);
        CHECK_BITS(x.links[k].radius, y.links[k].radius);
        checkSame(x.links[k].body, y.links[k].body);
      }
    }
  }
  CHECK_BITS(a.walker().foot_radius, b.walker().foot_radius);
  CHECK_BITS(a.contact.stiffness, b.contact.stiffness);
  CHECK_BITS(a.contact.dissipation, b.contact.dissipation);
  CHECK_BITS(a.contact.static_friction, b.contact.static_friction);
  CHECK_BITS(a.contact.dynamic_friction, b.contact.dynamic_friction);
  CHECK_BITS(a.contact.viscous_friction, b.contact.viscous_friction);
  CHECK_BITS(a.contact.transition_velocity, b.contact.transition_velocity);
  CHECK_BITS(a.ground.height, b.ground.height);
}

void checkSame(const Morphology& a, const Morphology& b) {
  BOOST_TEST(a.name == b.name);
  BOOST_TEST(a.description == b.description);
  checkSameBody(a, b);
  BOOST_REQUIRE_EQUAL(a.posture.size(), b.posture.size());
  for (std::size_t i = 0; i < a.posture.size(); ++i) CHECK_BITS(a.posture[i], b.posture[i]);
}

// ---- malformed variants of a preset ---------------------------------------------

Json presetDocument(const std::string& name = "arachnid") { return Json::parse(presetJson(name)); }

/// The issues parseMorphology reports for `text` (fails the test if it parses).
std::vector<MorphologyIssue> issuesOf(const std::string& text, std::string* what = nullptr) {
  try {
    parseMorphology(text, "test.json");
  } catch (const MorphologyError& e) {
    BOOST_TEST(e.source() == "test.json");
    if (what) *what = e.what();
    return e.issues();
  }
  BOOST_FAIL("parseMorphology accepted the malformed document");
  return {};
}

/// Applies `edit` to the arachnid preset and returns the problems reported.
std::vector<MorphologyIssue> issuesAfter(const std::function<void(Json&)>& edit,
                                         std::string* what = nullptr) {
  Json j = presetDocument();
  edit(j);
  return issuesOf(j.dump(2), what);
}

std::string describe(const std::vector<MorphologyIssue>& issues) {
  std::string s;
  for (const auto& i : issues) s += "\n  " + i.str();
  return s;
}

/// One malformed document and the single problem it must produce.
struct Case {
  const char* what;
  std::function<void(Json&)> edit;
  std::string path, value, expected;
};

/// Stands for a number a double cannot hold: replaced by 1e999 in the text.
constexpr double kMarker = 123456.25;

/// Applies the case's edit to the arachnid preset and checks that it gives exactly the
/// one problem the case names, in the loader's message format.
void checkSingleIssue(const Case& c) {
  BOOST_TEST_CONTEXT(c.what) {
    Json j = presetDocument();
    c.edit(j);
    std::string text = j.dump(2);
    const std::string marker = Json(kMarker).dump();
    for (auto at = text.find(marker); at != std::string::npos; at = text.find(marker))
      text.replace(at, marker.size(), "1e999");  // parses as infinity
    std::string what;
    const auto issues = issuesOf(text, &what);
    BOOST_TEST_REQUIRE(issues.size() == 1u, describe(issues));
    const MorphologyIssue& issue = issues[0];
    BOOST_TEST(issue.path == c.path);
    if (!c.value.empty()) BOOST_TEST(issue.value == c.value);
    // Messages with computed numbers are compared up to the numbers.
    if (c.expected.back() == ' ')
      BOOST_TEST(issue.expected.rfind(c.expected, 0) == 0, issue.expected);
    else
      BOOST_TEST(issue.expected == c.expected);
    const std::string line = (c.path.empty() ? "<document>" : c.path) + ": found " + issue.value +
                             ", expected " + issue.expected;
    BOOST_TEST(issue.str() == line);
    BOOST_TEST(what == "test.json: 1 problem(s):\n  " + line);
  }
}

/// Renames leg `i` of the document to `name`, posture keys included.
void renameLeg(Json& j, std::size_t i, const std::string& name) {
  const std::string old = j["legs"][i]["name"].get<std::string>();
  j["legs"][i]["name"] = name;
  for (const char* s : {"_hip_yaw", "_hip_pitch", "_knee"}) {
    j["posture"][name + s] = j["posture"][old + s];
    j["posture"].erase(old + s);
  }
}

/// A scratch path under the temporary directory, removed first.
std::string scratch(const std::string& name) {
  const std::string p = (std::filesystem::temp_directory_path() / ("walker_test_morphology_" + name)).string();
  std::filesystem::remove_all(p);
  return p;
}

/// The single issue loading `path` reports.
MorphologyIssue fileIssue(const std::string& path) {
  try {
    loadMorphologyFile(path);
  } catch (const MorphologyError& e) {
    BOOST_TEST(e.source() == path);
    BOOST_REQUIRE_EQUAL(e.issues().size(), 1u);
    return e.issues()[0];
  }
  BOOST_FAIL("loaded " << path);
  return {};
}

}  // namespace

// ---------------------------------------------------------------------------------
// Presets

BOOST_AUTO_TEST_CASE(preset_names) {
  BOOST_TEST(presetNames() == kPresets, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(presets_mass_joints_order_posture) {
  for (const std::string& name : kPresets) {
    BOOST_TEST_CONTEXT("preset " << name) {
      const Morphology m = preset(name);
      BOOST_TEST(m.name == name);
      BOOST_TEST(m.description.find("not known") != std::string::npos);
      BOOST_TEST(std::abs(m.totalMass() - 1.2) < 1e-12);
      // The same sum written out: 3 segments + 3 links per leg.
      double mass = m.walker().segments[0].body.mass + m.walker().segments[1].body.mass + m.walker().segments[2].body.mass;
      for (const Leg& leg : m.walker().legs)
        mass += leg.links[0].body.mass + leg.links[1].body.mass + leg.links[2].body.mass;
      BOOST_TEST(std::abs(mass - 1.2) < 1e-12);

      BOOST_TEST(m.jointCount() == 14);
      BOOST_TEST(m.joints().size() == 14u);
      BOOST_TEST(m.jointNames() == kPaperJointNames, boost::test_tools::per_element());
      BOOST_TEST(m.jointIndex("RR_hip_yaw") == 0);
      BOOST_TEST(m.jointIndex("FL_knee") == 8);
      BOOST_TEST(m.jointIndex("trunk_front") == 13);
      BOOST_TEST(m.jointIndex("nope") == -1);

      BOOST_REQUIRE_EQUAL(m.walker().legs.size(), 4u);
      const char* legNames[] = {"RR", "FR", "FL", "RL"};
      const char* segments[] = {"rear", "front", "front", "rear"};
      for (int i = 0; i < 4; ++i) {
        BOOST_TEST(m.walker().legs[i].name == legNames[i]);
        BOOST_TEST(m.walker().legs[i].segment == segments[i]);
      }
      BOOST_TEST(m.walker().trunk_joints[0].child == "rear");
      BOOST_TEST(m.walker().trunk_joints[1].child == "front");

      BOOST_REQUIRE_EQUAL(m.posture.size(), 14u);
      const auto joints = m.joints();
      for (int i = 0; i < 14; ++i) {
        BOOST_TEST_CONTEXT("joint " << joints[i]->name) {
          BOOST_TEST(joints[i]->lower <= m.posture[i]);
          BOOST_TEST(m.posture[i] <= joints[i]->upper);
          BOOST_TEST(joints[i]->torque_limit == 1.5);
        }
      }
      BOOST_TEST(validateMorphology(m).empty(), describe(validateMorphology(m)));
    }
  }
}

// Both presets are one robot in two postures, so a run can reconfigure between them.
BOOST_AUTO_TEST_CASE(presets_differ_only_in_posture) {
  const Morphology mammal = preset("mammal"), arachnid = preset("arachnid");
  checkSameBody(mammal, arachnid);
  const auto joints = mammal.joints();
  for (int i = 0; i < 14; ++i) {
    BOOST_TEST(joints[i]->lower <= arachnid.posture[i]);
    BOOST_TEST(arachnid.posture[i] <= joints[i]->upper);
  }
}

// The inertias are those of solid boxes (segments) and cylinders along x (links),
// about the centre of mass, to the 10 significant digits the files carry.
BOOST_AUTO_TEST_CASE(preset_inertias_are_boxes_and_cylinders) {
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(b); };
  for (const std::string& name : kPresets) {
    const Morphology m = preset(name);
    for (const TrunkSegment& s : m.walker().segments) {
      const double k = s.body.mass / 12, x = s.size[0], y = s.size[1], z = s.size[2];
      const Inertia& i = s.body.inertia;
      BOOST_TEST(close(i.ixx, k * (y * y + z * z)));
      BOOST_TEST(close(i.iyy, k * (x * x + z * z)));
      BOOST_TEST(close(i.izz, k * (x * x + y * y)));
      BOOST_TEST((i.ixy == 0 && i.ixz == 0 && i.iyz == 0));
      BOOST_TEST(s.body.com == (Vec3{0, 0, 0}));
    }
    for (const Leg& leg : m.walker().legs)
      for (const Link& l : leg.links) {
        const double mass = l.body.mass, r = l.radius, len = l.length;
        const Inertia& i = l.body.inertia;
        BOOST_TEST(close(i.ixx, mass * r * r / 2));
        BOOST_TEST(close(i.iyy, mass * (3 * r * r + len * len) / 12));
        BOOST_TEST(close(i.izz, mass * (3 * r * r + len * len) / 12));
        BOOST_TEST(l.body.com == (Vec3{len / 2, 0, 0}));
      }
  }
}

// Forward kinematics written here from the frame conventions of morphology.hpp: in
// both standing postures the four feet are level, below the trunk, and the trunk
// clears the ground.
BOOST_AUTO_TEST_CASE(preset_postures_stand) {
  using Eigen::AngleAxisd;
  using Eigen::Matrix3d;
  using Eigen::Vector3d;
  auto v = [](const Vec3& a) { return Vector3d(a[0], a[1], a[2]); };
  for (const std::string& name : kPresets) {
    BOOST_TEST_CONTEXT("preset " << name) {
      const Morphology m = preset(name);
      // Segment frame origins in the middle frame, trunk joints at their posture angles.
      std::map<std::string, Eigen::Isometry3d> segment;
      segment["middle"] = Eigen::Isometry3d::Identity();
      for (int k = 0; k < 2; ++k) {
        const TrunkJoint& tj = m.walker().trunk_joints[k];
        const double q = m.posture[m.jointIndex(tj.joint.name)];
        Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
        x.translate(v(tj.parent_point))
            .rotate(AngleAxisd(q, v(tj.joint.axis)))
            .translate(-v(tj.child_point));
        segment[tj.child] = x;
      }
      std::vector<Vector3d> feet, hips;
      for (const Leg& leg : m.walker().legs) {
        Eigen::Isometry3d x = segment.at(leg.segment);
        x.translate(v(leg.mount_position)).rotate(AngleAxisd(leg.mount_yaw, Vector3d::UnitZ()));
        hips.push_back(x.translation());
        for (int k = 0; k < 3; ++k) {
          const double q = m.posture[m.jointIndex(leg.joints[k].name)];
          x.rotate(AngleAxisd(q, v(leg.joints[k].axis)))
              .translate(Vector3d(leg.links[k].length, 0, 0));
        }
        feet.push_back(x.translation());
      }
      const double footZ = feet[0].z();
      for (const Vector3d& f : feet) BOOST_TEST(std::abs(f.z() - footZ) < 1e-12);
      BOOST_TEST(footZ < -0.05);  // well below the trunk centre
      // The ground touches the foot spheres; every segment's bottom is 3 cm above it.
      const double groundZ = footZ - m.walker().foot_radius;
      for (int s = 0; s < 3; ++s) {
        const double bottom =
            segment.at(m.walker().segments[s].name).translation().z() - m.walker().segments[s].size[2] / 2;
        BOOST_TEST(bottom - groundZ >= 0.03);
      }
      // Lateral reach of each foot beyond its hip.
      for (std::size_t i = 0; i < feet.size(); ++i) {
        const double reach = std::abs(feet[i].y()) - std::abs(hips[i].y());
        if (name == "mammal")
          BOOST_TEST(reach < 0.06);  // under the body
        else
          BOOST_TEST(reach > 0.09);  // sprawled
      }
    }
  }
}

// ---------------------------------------------------------------------------------
// Validation: one problem at a time, each with its path, value and message

BOOST_AUTO_TEST_CASE(each_problem_reported_with_path_value_expected) {
  const std::vector<Case> cases{
      {"missing key", [](Json& j) { j["legs"][2]["femur"].erase("mass"); }, "/legs/2/femur/mass",
       "<missing>", "a number"},
      {"missing object", [](Json& j) { j.erase("contact"); }, "/contact", "<missing>", "an object"},
      {"unknown key", [](Json& j) { j["legs"][0]["colour"] = "red"; }, "/legs/0/colour", "\"red\"",
       "no such key (known here: coxa, femur, hip_pitch, hip_yaw, knee, mount, name, segment, "
       "tibia)"},
      {"unknown segment", [](Json& j) { j["trunk"]["segments"]["tail"] = Json::object(); },
       "/trunk/segments/tail", "{}", "no such key (known here: front, middle, rear)"},
      {"wrong type: number", [](Json& j) { j["legs"][1]["coxa"]["length"] = "long"; },
       "/legs/1/coxa/length", "\"long\"", "a number"},
      {"wrong type: string", [](Json& j) { j["name"] = 3; }, "/name", "3", "a string"},
      {"wrong type: object", [](Json& j) { j["foot"] = 0.01; }, "/foot", "0.01", "an object"},
      {"wrong type: array", [](Json& j) { j["legs"] = Json::object(); }, "/legs", "{}",
       "an array of legs"},
      {"wrong length vec3",
       [](Json& j) {
         j["trunk"]["segments"]["rear"]["size"] = {0.1, 0.2};
       },
       "/trunk/segments/rear/size", "[0.1,0.2]", "an array of 3 numbers"},
      {"vec3 element type", [](Json& j) { j["legs"][0]["tibia"]["com"][1] = "x"; },
       "/legs/0/tibia/com/1", "\"x\"", "a number"},
      {"limits length", [](Json& j) { j["legs"][0]["knee"]["limits"] = {1.0}; },
       "/legs/0/knee/limits", "[1.0]", "an array of 2 numbers [lower, upper]"},
      // nlohmann refuses numbers that overflow a double; the reader says where.
      {"overflowing number", [](Json& j) { j["legs"][3]["femur"]["length"] = kMarker; },
       "/legs/3/femur/length", "1e999", "a finite number (this one overflows a double)"},
      {"overflowing negative number", [](Json& j) { j["ground"]["height"] = -kMarker; },
       "/ground/height", "-1e999", "a finite number (this one overflows a double)"},
      {"overflowing array element", [](Json& j) { j["legs"][1]["tibia"]["com"][2] = kMarker; },
       "/legs/1/tibia/com/2", "1e999", "a finite number (this one overflows a double)"},
      {"overflowing posture angle", [](Json& j) { j["posture"]["RL_knee"] = kMarker; },
       "/posture/RL_knee", "1e999", "a finite number (this one overflows a double)"},
      {"zero mass", [](Json& j) { j["legs"][2]["femur"]["mass"] = 0; }, "/legs/2/femur/mass", "0.0",
       "a number in (0, 1000] (kg per body)"},
      {"negative length", [](Json& j) { j["legs"][1]["tibia"]["length"] = -0.09; },
       "/legs/1/tibia/length", "-0.09", "a number in (0, 10] (m)"},
      {"zero radius", [](Json& j) { j["legs"][0]["coxa"]["radius"] = 0.0; }, "/legs/0/coxa/radius",
       "0.0", "a number in (0, 10] (m)"},
      {"zero size", [](Json& j) { j["trunk"]["segments"]["middle"]["size"][2] = 0.0; },
       "/trunk/segments/middle/size/2", "0.0", "a number in (0, 10] (m)"},
      {"negative segment mass", [](Json& j) { j["trunk"]["segments"]["front"]["mass"] = -0.12; },
       "/trunk/segments/front/mass", "-0.12", "a number in (0, 1000] (kg per body)"},
      {"zero foot radius", [](Json& j) { j["foot"]["radius"] = 0.0; }, "/foot/radius", "0.0",
       "a number in (0, 10] (m)"},
      {"zero stiffness", [](Json& j) { j["contact"]["stiffness"] = 0.0; }, "/contact/stiffness",
       "0.0", "a number in (0, 1e+13] (Pa)"},
      {"negative torque limit", [](Json& j) { j["legs"][1]["hip_pitch"]["torque_limit"] = -1.5; },
       "/legs/1/hip_pitch/torque_limit", "-1.5", "a number in (0, 100000] (N m)"},
      {"zero speed limit", [](Json& j) { j["trunk"]["joints"][1]["speed_limit"] = 0.0; },
       "/trunk/joints/1/speed_limit", "0.0", "a number in (0, 10000] (rad/s)"},
      {"zero transition velocity", [](Json& j) { j["contact"]["transition_velocity"] = 0.0; },
       "/contact/transition_velocity", "0.0", "a number in (0, 100] (m/s)"},
      {"negative dissipation", [](Json& j) { j["contact"]["dissipation"] = -0.5; },
       "/contact/dissipation", "-0.5", "a number in [0, 10000] (s/m)"},
      {"negative viscous friction", [](Json& j) { j["contact"]["viscous_friction"] = -0.1; },
       "/contact/viscous_friction", "-0.1", "a number in [0, 10000] (s/m)"},
      {"negative dynamic friction", [](Json& j) { j["contact"]["dynamic_friction"] = -0.1; },
       "/contact/dynamic_friction", "-0.1", "a number in [0, 10]"},
      {"negative static friction", [](Json& j) { j["contact"]["static_friction"] = -0.5; },
       "/contact/static_friction", "-0.5", "a number in [0, 10]"},
      {"static < dynamic friction", [](Json& j) { j["contact"]["static_friction"] = 0.5; },
       "/contact/static_friction", "0.5", "a number >= dynamic_friction (0.7)"},
      {"inertia not positive definite",
       [](Json& j) {
         // ixx = iyy = 1e-5 with ixy = 2e-5: principal moments -1e-5, 1e-5 (and izz).
         Json& i = j["legs"][0]["femur"]["inertia"];
         i = {{"ixx", 1e-5}, {"iyy", 1e-5}, {"izz", 1e-5},
              {"ixy", 2e-5}, {"ixz", 0.0},  {"iyz", 0.0}};
       },
       "/legs/0/femur/inertia",
       "{\"ixx\":1e-05,\"iyy\":1e-05,\"izz\":1e-05,\"ixy\":2e-05,\"ixz\":0.0,\"iyz\":0.0}",
       "a positive-definite inertia matrix (principal moments found: "},
      {"inertia violates the triangle inequality",
       [](Json& j) {
         Json& i = j["trunk"]["segments"]["front"]["inertia"];
         i = {{"ixx", 1.0}, {"iyy", 2.0}, {"izz", 3.5}, {"ixy", 0.0}, {"ixz", 0.0}, {"iyz", 0.0}};
       },
       "/trunk/segments/front/inertia",
       "{\"ixx\":1.0,\"iyy\":2.0,\"izz\":3.5,\"ixy\":0.0,\"ixz\":0.0,\"iyz\":0.0}",
       "principal moments obeying the triangle inequality I1 + I2 >= I3 (found: 1.0, 2.0, 3.5)"},
      {"inertia component mistyped", [](Json& j) { j["legs"][2]["coxa"]["inertia"]["ixy"] = true; },
       "/legs/2/coxa/inertia/ixy", "true", "a number"},
      {"inverted limits",
       [](Json& j) {
         j["legs"][3]["knee"]["limits"] = {2.3, -2.3};
       },
       "/legs/3/knee/limits", "[2.3,-2.3]", "limits [lower, upper] with lower < upper"},
      {"empty limits",
       [](Json& j) {
         j["trunk"]["joints"][0]["limits"] = {0.0, 0.0};
       },
       "/trunk/joints/0/limits", "[0.0,0.0]", "limits [lower, upper] with lower < upper"},
      {"zero axis",
       [](Json& j) {
         j["legs"][0]["hip_pitch"]["axis"] = {0, 0, 0};
       },
       "/legs/0/hip_pitch/axis", "[0.0,0.0,0.0]", "a non-zero axis (norm >= 1e-12)"},
      {"tiny axis",
       [](Json& j) {
         j["trunk"]["joints"][1]["axis"] = {0.0, 0.0, 1e-13};
       },
       "/trunk/joints/1/axis", "[0.0,0.0,1e-13]", "a non-zero axis (norm >= 1e-12)"},
      {"posture above limit", [](Json& j) { j["posture"]["RR_knee"] = 2.5; }, "/posture/RR_knee",
       "2.5", "an angle within the joint limits [-2.3, 2.3]"},
      {"posture below limit", [](Json& j) { j["posture"]["trunk_front"] = -0.7; },
       "/posture/trunk_front", "-0.7", "an angle within the joint limits [-0.6, 0.6]"},
      {"posture missing a joint", [](Json& j) { j["posture"].erase("FL_knee"); },
       "/posture/FL_knee", "<missing>", "a number"},
      {"posture names an unknown joint", [](Json& j) { j["posture"]["XX_knee"] = 0.1; },
       "/posture/XX_knee", "0.1",
       "no such key (the posture names every joint: \"RR_hip_yaw\", \"RR_hip_pitch\", \"RR_knee\", "
       "\"FR_hip_yaw\", \"FR_hip_pitch\", \"FR_knee\", \"FL_hip_yaw\", \"FL_hip_pitch\", "
       "\"FL_knee\", "
       "\"RL_hip_yaw\", \"RL_hip_pitch\", \"RL_knee\", \"trunk_rear\", \"trunk_front\")"},
      {"posture angle mistyped", [](Json& j) { j["posture"]["RL_hip_pitch"] = "up"; },
       "/posture/RL_hip_pitch", "\"up\"", "a number"},
      {"fewer than two legs",
       [](Json& j) {
         j["legs"] = Json::array({j["legs"][0]});
         for (const char* l : {"FR", "FL", "RL"})
           for (const char* s : {"_hip_yaw", "_hip_pitch", "_knee"})
             j["posture"].erase(std::string(l) + s);
       },
       "/legs", "<1 legs>", "at least 2 legs"},
      {"duplicate leg name",
       [](Json& j) {
         j["legs"][1]["name"] = "RR";
         for (const char* s : {"_hip_yaw", "_hip_pitch", "_knee"})
           j["posture"].erase(std::string("FR") + s);
       },
       "/legs/1/name", "\"RR\"", "a unique leg name (/legs/0/name has it too)"},
      {"duplicate joint name",
       [](Json& j) {
         j["trunk"]["joints"][1]["name"] = "trunk_rear";
         j["posture"].erase("trunk_front");
       },
       "/trunk/joints/1/name", "\"trunk_rear\"",
       "a unique joint name (the joint named by /trunk/joints/0/name has it too)"},
      {"trunk joint named like a leg joint",
       [](Json& j) {
         j["trunk"]["joints"][0]["name"] = "FL_knee";
         j["posture"].erase("trunk_rear");
         j["posture"]["FL_knee"] = 0.5;  // inside both joints' limits
       },
       "/trunk/joints/0/name", "\"FL_knee\"",
       "a unique joint name (the joint named by /legs/2/name has it too)"},
      {"empty leg name", [](Json& j) { j["legs"][0]["name"] = ""; }, "/legs/0/name", "\"\"",
       "a non-empty string"},
      {"empty morphology name", [](Json& j) { j["name"] = ""; }, "/name", "\"\"",
       "a non-empty string"},
      {"leg on an unknown segment", [](Json& j) { j["legs"][0]["segment"] = "tail"; },
       "/legs/0/segment", "\"tail\"", "one of \"rear\", \"middle\", \"front\""},
      {"trunk joint 0 child", [](Json& j) { j["trunk"]["joints"][0]["child"] = "front"; },
       "/trunk/joints/0/child", "\"front\"",
       "\"rear\" (trunk joint 0 carries the rear segment, joint 1 the front)"},
      {"one trunk joint",
       [](Json& j) {
         j["trunk"]["joints"].erase(1);
         j["posture"].erase("trunk_front");
       },
       "/trunk/joints", "", "an array of 2 trunk joints (rear, front)"},
      {"schema_version 2", [](Json& j) { j["schema_version"] = 2; }, "/schema_version", "2", "1"},
      {"schema_version as text", [](Json& j) { j["schema_version"] = "1"; }, "/schema_version",
       "\"1\"", "an integer"},
      {"schema_version fractional", [](Json& j) { j["schema_version"] = 1.5; }, "/schema_version",
       "1.5", "an integer"},
      {"root not an object",
       [](Json& j) {
         j = Json::array({1, 2});
       },
       "", "[1,2]", "an object"},
  };

  for (const Case& c : cases) checkSingleIssue(c);
}

BOOST_AUTO_TEST_CASE(renamed_key_is_missing_plus_unknown) {
  const auto issues = issuesAfter([](Json& j) {
    Json& c = j["contact"];
    c["stifness"] = c["stiffness"];
    c.erase("stiffness");
  });
  BOOST_TEST_REQUIRE(issues.size() == 2u, describe(issues));
  BOOST_TEST(issues[0].path == "/contact/stiffness");
  BOOST_TEST(issues[0].value == "<missing>");
  BOOST_TEST(issues[1].path == "/contact/stifness");
  BOOST_TEST(issues[1].value == "1000000.0");
  BOOST_TEST(issues[1].expected.rfind("no such key", 0) == 0);
}

BOOST_AUTO_TEST_CASE(every_problem_of_a_document_is_reported) {
  std::string what;
  const auto issues = issuesAfter(
      [](Json& j) {
        j["legs"][0]["femur"].erase("mass");                       // missing
        j["legs"][1]["tibia"]["radius"] = "thin";                  // wrong type
        j["legs"][2]["coxa"]["length"] = -1.0;                     // not positive
        j["legs"][3]["colour"] = "red";                            // unknown key
        j["trunk"]["joints"][1]["limits"] = {0.6, -0.6};           // inverted
        j["contact"]["static_friction"] = 0.1;                     // below dynamic friction
        j["posture"]["RR_knee"] = 3.0;                             // outside the limits
        j["posture"].erase("RL_hip_yaw");                          // missing posture
        j["trunk"]["segments"]["middle"]["inertia"]["izz"] = 1.0;  // triangle inequality
        j["schema_version"] = 7;
      },
      &what);
  const std::set<std::string> expected{
      "/legs/0/femur/mass", "/legs/1/tibia/radius",   "/legs/2/coxa/length",
      "/legs/3/colour",     "/trunk/joints/1/limits", "/contact/static_friction",
      "/posture/RR_knee",   "/posture/RL_hip_yaw",    "/trunk/segments/middle/inertia",
      "/schema_version"};
  std::set<std::string> found;
  for (const auto& i : issues) found.insert(i.path);
  BOOST_TEST(issues.size() == expected.size(), describe(issues));
  BOOST_TEST(found == expected, boost::test_tools::per_element());
  BOOST_TEST(what.rfind("test.json: 10 problem(s):\n  ", 0) == 0, what);
  for (const auto& i : issues) BOOST_TEST(what.find("\n  " + i.str()) != std::string::npos);
}

// A missing object is one problem, not one per key inside it.
BOOST_AUTO_TEST_CASE(missing_parent_is_reported_once) {
  const auto issues = issuesAfter([](Json& j) {
    j["legs"][1].erase("femur");
    j.erase("posture");
    j["trunk"].erase("segments");
  });
  BOOST_TEST_REQUIRE(issues.size() == 3u, describe(issues));
  BOOST_TEST(issues[0].path == "/trunk/segments");
  BOOST_TEST(issues[1].path == "/legs/1/femur");
  BOOST_TEST(issues[2].path == "/posture");
}

BOOST_AUTO_TEST_CASE(syntax_error) {
  std::string what;
  // The '}' where a value belongs is the 10th byte.
  const auto issues = issuesOf("{\"name\": }", &what);
  BOOST_TEST_REQUIRE(issues.size() == 1u);
  BOOST_TEST(issues[0].path == "");
  BOOST_TEST(issues[0].value == "<syntax error at byte 10>");
  BOOST_TEST(issues[0].expected.rfind("valid JSON (parse error at line 1, column 10: ", 0) == 0,
             issues[0].expected);
  BOOST_TEST(what.rfind("test.json: 1 problem(s):\n  <document>: found <syntax error at byte 10>",
                        0) == 0);
}

BOOST_AUTO_TEST_CASE(empty_text_is_a_syntax_error) {
  const auto issues = issuesOf("");
  BOOST_TEST_REQUIRE(issues.size() == 1u);
  BOOST_TEST(issues[0].value == "<syntax error at byte 1>");
}

BOOST_AUTO_TEST_CASE(unreadable_files) {
  for (const std::string& path :
       {std::string("/nonexistent/walker.json"), std::string(WALKER_SOURCE_DIR)}) {
    BOOST_TEST_CONTEXT(path) {
      try {
        loadMorphologyFile(path);
        BOOST_FAIL("loaded an unreadable file");
      } catch (const MorphologyError& e) {
        BOOST_TEST(e.source() == path);
        BOOST_TEST_REQUIRE(e.issues().size() == 1u);
        BOOST_TEST(e.issues()[0].path == "");
        BOOST_TEST(e.issues()[0].value.rfind("<cannot read the file: ", 0) == 0,
                   e.issues()[0].value);
        BOOST_TEST(e.issues()[0].expected == "a readable morphology JSON file");
        BOOST_TEST(std::string(e.what()).rfind(
                       path + ": 1 problem(s):\n  <document>: found <cannot read", 0) == 0,
                   e.what());
      }
    }
  }
}

// Non-unit axes are normalised on load; unit axes are kept bit for bit.
BOOST_AUTO_TEST_CASE(axes_are_normalised) {
  Json j = presetDocument();
  j["legs"][0]["hip_pitch"]["axis"] = {0.0, 3.0, 4.0};
  j["trunk"]["joints"][0]["axis"] = {0.0, 0.0, 2.0};
  const Morphology m = parseMorphology(j.dump());
  BOOST_TEST(m.walker().legs[0].joints[1].axis == (Vec3{0.0, 0.6, 0.8}));
  BOOST_TEST(m.walker().trunk_joints[0].joint.axis == (Vec3{0.0, 0.0, 1.0}));
  checkSame(parseMorphology(toJson(m)), m);
}

// ---------------------------------------------------------------------------------
// validateMorphology on structs built in code: the same rules, the same paths

BOOST_AUTO_TEST_CASE(validate_struct_built_in_code) {
  const Morphology good = preset("mammal");
  BOOST_TEST(validateMorphology(good).empty());

  struct StructCase {
    const char* what;
    std::function<void(Morphology&)> edit;
    std::string path, value, expected;
  };
  const std::vector<StructCase> cases{
      {"negative mass", [](Morphology& m) { m.walker().legs[2].links[1].body.mass = -1; },
       "/legs/2/femur/mass", "-1.0", "a number in (0, 1000] (kg per body)"},
      {"NaN com", [](Morphology& m) { m.walker().segments[1].body.com[2] = std::nan(""); },
       "/trunk/segments/middle/com/2", "nan", "a finite number"},
      {"non-unit axis",
       [](Morphology& m) {
         m.walker().legs[1].joints[0].axis = {0, 0, 2};
       },
       "/legs/1/hip_yaw/axis", "[0.0,0.0,2.0]", "a unit axis"},
      {"posture size", [](Morphology& m) { m.posture.pop_back(); }, "/posture", "<13 angles>",
       "14 angles, one per joint"},
      {"posture outside limits", [](Morphology& m) { m.posture[13] = 1.0; }, "/posture/trunk_front",
       "1.0", "an angle within the joint limits [-0.6, 0.6]"},
      {"leg joint name not derived", [](Morphology& m) { m.walker().legs[3].joints[2].name = "RL_elbow"; },
       "/legs/3/knee/name", "\"RL_elbow\"",
       "\"RL_knee\" (leg joint names are derived from the leg name)"},
      {"segment order", [](Morphology& m) { std::swap(m.walker().segments[0].name, m.walker().segments[2].name); },
       "/trunk/segments/rear/name", "\"front\"",
       "\"rear\" (the segments are rear, middle, front in that order)"},
      {"schema version", [](Morphology& m) { m.schema_version = 0; }, "/schema_version", "0", "1"},
      {"no legs",
       [](Morphology& m) {
         m.walker().legs.clear();
         m.posture = {0.0, 0.0};
       },
       "/legs", "<0 legs>", "at least 2 legs"},
  };
  for (const StructCase& c : cases) {
    BOOST_TEST_CONTEXT(c.what) {
      Morphology m = good;
      c.edit(m);
      const auto issues = validateMorphology(m);
      // Swapping two segment names breaks two of them.
      BOOST_TEST_REQUIRE(issues.size() >= 1u);
      BOOST_TEST(issues[0].path == c.path, describe(issues));
      BOOST_TEST(issues[0].value == c.value);
      BOOST_TEST(issues[0].expected == c.expected);
      if (std::string(c.what) != "segment order") BOOST_TEST(issues.size() == 1u, describe(issues));
    }
  }
}

// ---------------------------------------------------------------------------------
// Round trip and loading

BOOST_AUTO_TEST_CASE(round_trip_presets) {
  for (const std::string& name : kPresets) {
    BOOST_TEST_CONTEXT("preset " << name) {
      const Morphology m = preset(name);
      const std::string json = toJson(m);
      checkSame(parseMorphology(json), m);
      BOOST_TEST(toJson(parseMorphology(json)) == json);  // a fixed point
    }
  }
}

// Doubles that do not print short, signed zeros and extremes (of the accepted ranges)
// survive the trip exactly.
BOOST_AUTO_TEST_CASE(round_trip_awkward_numbers) {
  Morphology m = preset("arachnid");
  m.name = "awkward-Name_2.0";
  m.description = "unicode: \xce\xbc, \"quoted\" / newline:\n, tab:\t";
  m.walker().legs[0].links[0].body.mass = 0.1 + 0.2;
  m.walker().legs[1].links[2].length = 1.0 / 3.0;
  m.walker().legs[2].mount_position = {-0.0, 1e-300, 4.9406564584124654e-324};  // denormal
  m.walker().segments[1].body.inertia.ixy = -1e-9 / 7;
  m.contact.stiffness = std::nextafter(limits::kMaxStiffness, 0.0);
  m.ground.height = -0.0;
  m.posture[3] = std::nextafter(0.3, 1.0);
  m.walker().legs[3].joints[1].axis = {std::sqrt(0.5), std::sqrt(0.5), 0.0};
  BOOST_TEST_REQUIRE(validateMorphology(m).empty(), describe(validateMorphology(m)));
  checkSame(parseMorphology(toJson(m)), m);
}

// A joint's stop: absent, the defaults (and nothing written); either key alone, or both,
// read back as written; an unknown key inside it refused by name.
BOOST_AUTO_TEST_CASE(joint_stops_are_read_and_written) {
  const Morphology plain = preset("arachnid");
  for (const JointSpec* j : plain.joints()) {
    BOOST_TEST(!j->stop_stiffness.has_value());
    BOOST_TEST(j->stop_dissipation == walker::kStopDissipation);
  }
  BOOST_TEST(toJson(plain).find("\"stop\"") == std::string::npos);
  Morphology m = plain;
  m.walker().legs[0].joints[2].stop_stiffness = 12.5;
  m.walker().legs[1].joints[0].stop_dissipation = 0.25;
  m.walker().trunk_joints[1].joint.stop_stiffness = 7.0;
  m.walker().trunk_joints[1].joint.stop_dissipation = 0.0;
  const Morphology back = parseMorphology(toJson(m));
  const std::vector<const JointSpec*> a = m.joints(), b = back.joints();
  BOOST_TEST_REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    BOOST_TEST_INFO(a[k]->name);
    BOOST_TEST((a[k]->stop_stiffness == b[k]->stop_stiffness));
    BOOST_TEST(a[k]->stop_dissipation == b[k]->stop_dissipation);
  }
  checkSingleIssue({"an unknown key in a stop",
                    [](Json& d) { d["legs"][0]["knee"]["stop"]["give"] = 1.0; },
                    "/legs/0/knee/stop/give", "1.0",
                    "no such key (known here: dissipation, stiffness)"});
}

BOOST_AUTO_TEST_CASE(shipped_files_are_the_presets) {
  for (const std::string& name : kPresets) {
    BOOST_TEST_CONTEXT("preset " << name) {
      const std::string path = shippedPresetPath(name);
      BOOST_TEST(presetJson(name) == readFile(path));
      checkSame(loadMorphologyFile(path), preset(name));
      checkSame(loadMorphology(path), preset(name));
      checkSame(loadMorphology(name), preset(name));
    }
  }
}

BOOST_AUTO_TEST_CASE(unknown_preset) {
  try {
    preset("insect");
    BOOST_FAIL("accepted an unknown preset");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()) ==
               "unknown morphology preset \"insect\" (known: \"mammal\", \"arachnid\")");
  }
  BOOST_CHECK_THROW(presetJson("insect"), std::invalid_argument);
  try {
    loadMorphology("insect");
    BOOST_FAIL("accepted neither a preset nor a file");
  } catch (const MorphologyError& e) {
    BOOST_TEST_REQUIRE(e.issues().size() == 1u);
    BOOST_TEST(e.issues()[0].expected.find("\"mammal\", \"arachnid\"") != std::string::npos);
  }
}

// ---------------------------------------------------------------------------------
// Limits on input: physical ranges, safe names, nesting, size and file type

BOOST_AUTO_TEST_CASE(values_outside_the_physical_ranges_are_refused) {
  const std::string kRad = "a number in [-6.28319, 6.28319] (rad: 2 pi)";
  const std::vector<Case> cases{
      {"a mass of 1e308 kg", [](Json& j) { j["legs"][1]["femur"]["mass"] = 1e308; },
       "/legs/1/femur/mass", "1e+308", "a number in (0, 1000] (kg per body)"},
      {"a femur 1e308 m long", [](Json& j) { j["legs"][1]["femur"]["length"] = 1e308; },
       "/legs/1/femur/length", "1e+308", "a number in (0, 10] (m)"},
      {"a segment 11 m long", [](Json& j) { j["trunk"]["segments"]["rear"]["size"][0] = 11.0; },
       "/trunk/segments/rear/size/0", "11.0", "a number in (0, 10] (m)"},
      {"a link radius of 1e300 m", [](Json& j) { j["legs"][2]["coxa"]["radius"] = 1e300; },
       "/legs/2/coxa/radius", "1e+300", "a number in (0, 10] (m)"},
      {"a foot radius of 11 m", [](Json& j) { j["foot"]["radius"] = 11.0; }, "/foot/radius",
       "11.0", "a number in (0, 10] (m)"},
      {"a centre of mass 20 m away", [](Json& j) { j["legs"][0]["tibia"]["com"][0] = -20.0; },
       "/legs/0/tibia/com/0", "-20.0", "a number in [-10, 10] (m)"},
      {"a mount 1e308 m away", [](Json& j) { j["legs"][3]["mount"]["position"][1] = 1e308; },
       "/legs/3/mount/position/1", "1e+308", "a number in [-10, 10] (m)"},
      {"a trunk joint 1e308 m away",
       [](Json& j) { j["trunk"]["joints"][0]["parent_point"][2] = -1e308; },
       "/trunk/joints/0/parent_point/2", "-1e+308", "a number in [-10, 10] (m)"},
      {"a mount yaw of 1e308 rad", [](Json& j) { j["legs"][2]["mount"]["yaw"] = 1e308; },
       "/legs/2/mount/yaw", "1e+308", kRad},
      {"a joint limit beyond 2 pi", [](Json& j) { j["legs"][0]["knee"]["limits"][0] = -7.0; },
       "/legs/0/knee/limits/0", "-7.0", kRad},
      {"a ground 1e308 m high", [](Json& j) { j["ground"]["height"] = 1e308; }, "/ground/height",
       "1e+308", "a number in [-1000, 1000] (m)"},
      {"a torque limit of 1e6 N m", [](Json& j) { j["legs"][1]["knee"]["torque_limit"] = 1e6; },
       "/legs/1/knee/torque_limit", "1000000.0", "a number in (0, 100000] (N m)"},
      {"a speed limit of 1e5 rad/s",
       [](Json& j) { j["trunk"]["joints"][1]["speed_limit"] = 1e5; },
       "/trunk/joints/1/speed_limit", "100000.0", "a number in (0, 10000] (rad/s)"},
      {"a joint stop of stiffness 0",
       [](Json& j) { j["legs"][0]["knee"]["stop"]["stiffness"] = 0.0; },
       "/legs/0/knee/stop/stiffness", "0.0", "a number in (0, 1e+09] (N m/rad)"},
      {"a joint stop of stiffness 1e10 N m/rad",
       [](Json& j) { j["trunk"]["joints"][0]["stop"]["stiffness"] = 1e10; },
       "/trunk/joints/0/stop/stiffness", "10000000000.0", "a number in (0, 1e+09] (N m/rad)"},
      {"a joint stop of dissipation -1 s/rad",
       [](Json& j) { j["legs"][2]["hip_yaw"]["stop"]["dissipation"] = -1.0; },
       "/legs/2/hip_yaw/stop/dissipation", "-1.0", "a number in [0, 10000] (s/rad)"},
      {"a stiffness of 1e14 Pa", [](Json& j) { j["contact"]["stiffness"] = 1e14; },
       "/contact/stiffness", "100000000000000.0", "a number in (0, 1e+13] (Pa)"},
      {"a dissipation of 1e5 s/m", [](Json& j) { j["contact"]["dissipation"] = 1e5; },
       "/contact/dissipation", "100000.0", "a number in [0, 10000] (s/m)"},
      {"a friction coefficient of 11", [](Json& j) { j["contact"]["static_friction"] = 11.0; },
       "/contact/static_friction", "11.0", "a number in [0, 10]"},
      {"a transition velocity of 1e3 m/s",
       [](Json& j) { j["contact"]["transition_velocity"] = 1e3; },
       "/contact/transition_velocity", "1000.0", "a number in (0, 100] (m/s)"},
      // The rear segment weighs 0.12 kg: |I| <= 0.12 kg x (10 m)^2 = 12 kg m^2.
      {"an inertia of 1e308 kg m^2",
       [](Json& j) { j["trunk"]["segments"]["rear"]["inertia"]["ixx"] = 1e308; },
       "/trunk/segments/rear/inertia/ixx", "1e+308",
       "a number in [-12, 12] (kg m^2: mass x (10 m)^2, a radius of gyration of at most 10 m)"},
      {"a total mass over 10 t",
       [](Json& j) {
         // 15 bodies of 900 kg each: every one in range, 13.5 t together.
         for (const char* seg : {"rear", "middle", "front"}) j["trunk"]["segments"][seg]["mass"] = 900;
         for (Json& leg : j["legs"])
           for (const char* link : {"coxa", "femur", "tibia"}) leg[link]["mass"] = 900;
       },
       "", "<total mass 13500.0 kg>", "a total mass of at most 10000 kg"},
  };
  for (const Case& c : cases) checkSingleIssue(c);
  // Just inside every bound: accepted.
  Json j = presetDocument();
  j["legs"][1]["femur"]["length"] = 10.0;
  j["legs"][0]["tibia"]["com"][0] = -10.0;
  j["ground"]["height"] = -1000.0;
  j["contact"]["stiffness"] = 1e13;
  j["legs"][2]["mount"]["yaw"] = limits::kMaxAngle;
  BOOST_CHECK_NO_THROW(parseMorphology(j.dump()));
}

// Names become CSV columns, file names and plot labels.
BOOST_AUTO_TEST_CASE(names_outside_the_safe_set_are_refused) {
  const std::string kRule =
      "a name of 1 to 64 characters from A-Z a-z 0-9 _ . - starting with a letter or a digit";
  const std::vector<Case> cases{
      {"a comma in a leg name", [](Json& j) { renameLeg(j, 0, "R,R"); }, "/legs/0/name",
       "\"R,R\"", kRule},
      {"a quote in a leg name", [](Json& j) { renameLeg(j, 1, "F'R"); }, "/legs/1/name",
       "\"F'R\"", kRule},
      {"a line break in a leg name", [](Json& j) { renameLeg(j, 2, "F\nL"); }, "/legs/2/name",
       "\"F\\nL\"", kRule},
      {"a leg name starting with _", [](Json& j) { renameLeg(j, 3, "_RL"); }, "/legs/3/name",
       "\"_RL\"", kRule},
      {"a leg name of 65 characters", [](Json& j) { renameLeg(j, 0, std::string(65, 'L')); },
       "/legs/0/name", "", kRule},
      {"a space in a trunk joint name",
       [](Json& j) {
         j["trunk"]["joints"][0]["name"] = "trunk rear";
         j["posture"]["trunk rear"] = j["posture"]["trunk_rear"];
         j["posture"].erase("trunk_rear");
       },
       "/trunk/joints/0/name", "\"trunk rear\"", kRule},
      {"a slash in the morphology name", [](Json& j) { j["name"] = "../arachnid"; }, "/name",
       "\"../arachnid\"", kRule},
  };
  for (const Case& c : cases) checkSingleIssue(c);
  Json j = presetDocument();
  renameLeg(j, 0, "P12R-left.v2");
  j["name"] = "arachnid-6legs";
  BOOST_CHECK_NO_THROW(parseMorphology(j.dump()));
}

BOOST_AUTO_TEST_CASE(deep_nesting_is_refused_before_parsing) {
  // The reproduction of the stack overflow: 100000 nested arrays.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const auto issues = issuesOf(deep);
  BOOST_TEST_REQUIRE(issues.size() == 1u);
  BOOST_TEST(issues[0].path == "");
  BOOST_TEST(issues[0].value ==
             "<arrays and objects nested 100000 levels deep (level 65 opens at byte 65)>");
  BOOST_TEST(issues[0].expected == "JSON nested at most 64 levels deep");
  // An unknown key holding a value that takes the document to exactly 64 levels is
  // parsed (and refused as a key); one level more is refused unparsed.  Levels: the
  // document 1, "extra" 2, 61 objects 3..63, the array 64.
  Json j = presetDocument();
  Json wrapped = Json::object();
  Json* at = &wrapped;
  for (int level = 3; level < 64; ++level) at = &((*at)["k"] = Json::object());
  (*at)["k"] = Json::array({1});
  j["extra"] = wrapped;
  BOOST_TEST(issuesOf(j.dump())[0].path == "/extra");
  (*at)["k"] = Json::array({Json::array({1})});
  j["extra"] = wrapped;
  BOOST_TEST(issuesOf(j.dump())[0].value.rfind("<arrays and objects nested 65 levels deep", 0) == 0);
}

BOOST_AUTO_TEST_CASE(only_regular_files_are_read) {
  const std::string fifo = scratch("fifo");
  BOOST_REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // Opening a FIFO for reading would wait for a writer: it is refused at once instead.
  BOOST_TEST(fileIssue(fifo).value == "<cannot read the file: it is a FIFO (named pipe), not a regular file>");
  BOOST_TEST(fileIssue("/dev/zero").value ==
             "<cannot read the file: it is a character device, not a regular file>");
  BOOST_TEST(fileIssue(std::string(WALKER_SOURCE_DIR)).value ==
             "<cannot read the file: it is a directory, not a regular file>");
  std::filesystem::remove(fifo);

  // Larger than 16 MiB: refused from its size, without reading it (a sparse file).
  const std::string big = scratch("big.json");
  std::ofstream(big) << "{}";
  std::filesystem::resize_file(big, (std::uintmax_t(17) << 20));
  const MorphologyIssue issue = fileIssue(big);
  BOOST_TEST(issue.value == "<a file of 17825792 bytes>");
  BOOST_TEST(issue.expected == "a file of at most 16777216 bytes");
  std::filesystem::remove(big);

  // An empty file is a syntax error, not a crash.
  const std::string empty = scratch("empty.json");
  std::ofstream{empty};
  BOOST_TEST(fileIssue(empty).value == "<syntax error at byte 1>");
  std::filesystem::remove(empty);
}

// ---------------------------------------------------------------------------------
// Generated morphologies: withLegCount

namespace {

/// A leg's mount position in the middle segment frame at q = 0.
Vec3 mountInMiddleFrame(const Morphology& m, const Leg& leg) {
  Vec3 o{0, 0, 0};
  const TrunkJoint* tj = leg.segment == "rear" ? &m.walker().trunk_joints[0]
                         : leg.segment == "front" ? &m.walker().trunk_joints[1] : nullptr;
  if (tj)
    for (int a = 0; a < 3; ++a) o[a] = tj->parent_point[a] - tj->child_point[a];
  return {leg.mount_position[0] + o[0], leg.mount_position[1] + o[1], leg.mount_position[2] + o[2]};
}

double legMass(const Leg& leg) {
  return leg.links[0].body.mass + leg.links[1].body.mass + leg.links[2].body.mass;
}

}  // namespace

BOOST_AUTO_TEST_CASE(with_leg_count_is_valid_for_any_even_count) {
  for (const std::string& name : kPresets) {
    const Morphology base = preset(name);
    for (int legs : {2, 4, 6, 8, 10, 12, 20}) {
      BOOST_TEST_CONTEXT(name << ", " << legs << " legs") {
        const Morphology m = withLegCount(base, legs);
        const std::vector<MorphologyIssue> issues = validateMorphology(m);
        BOOST_TEST(issues.empty(), describe(issues));
        BOOST_TEST(m.walker().legs.size() == static_cast<std::size_t>(legs));
        BOOST_TEST(m.jointCount() == 3 * legs + 2);
        const std::vector<std::string> names = m.jointNames();
        BOOST_TEST(names.size() == static_cast<std::size_t>(3 * legs + 2));
        BOOST_TEST(std::set<std::string>(names.begin(), names.end()).size() == names.size());
        std::set<std::string> leg_names;
        for (const Leg& leg : m.walker().legs) leg_names.insert(leg.name);
        BOOST_TEST(leg_names.size() == m.walker().legs.size());
        BOOST_TEST(names[3 * legs] == base.walker().trunk_joints[0].joint.name);
        BOOST_TEST(names[3 * legs + 1] == base.walker().trunk_joints[1].joint.name);
        // The mass grows with the legs: trunk + legs x the copied leg's mass.
        const double trunk = base.walker().segments[0].body.mass + base.walker().segments[1].body.mass +
                             base.walker().segments[2].body.mass;
        BOOST_TEST(m.totalMass() == trunk + legs * legMass(base.walker().legs[0]),
                   boost::test_tools::tolerance(1e-12));
        // It survives the JSON round trip (parseMorphology validates it again).
        const Morphology back = parseMorphology(toJson(m), m.name);
        checkSame(back, m);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(with_leg_count_order_and_placement) {
  const Morphology base = preset("arachnid");
  for (int legs : {2, 4, 6, 8, 12}) {
    BOOST_TEST_CONTEXT(legs << " legs") {
      const Morphology m = withLegCount(base, legs);
      const int pairs = legs / 2;
      // Once round the body from the rear right: right legs rear to front, left legs
      // front to rear; leg i and leg legs-1-i form a pair at one station.
      for (int k = 0; k < pairs; ++k) {
        const Vec3 r = mountInMiddleFrame(m, m.walker().legs[k]);
        const Vec3 l = mountInMiddleFrame(m, m.walker().legs[legs - 1 - k]);
        BOOST_TEST(r[1] < 0);
        BOOST_TEST(l[1] > 0);
        BOOST_TEST(r[0] == l[0], boost::test_tools::tolerance(1e-12));
        BOOST_TEST(m.walker().legs[k].name.back() == 'R');
        BOOST_TEST(m.walker().legs[legs - 1 - k].name.back() == 'L');
        BOOST_TEST(m.walker().legs[k].name.substr(0, m.walker().legs[k].name.size() - 1) ==
                   m.walker().legs[legs - 1 - k].name.substr(0, m.walker().legs[legs - 1 - k].name.size() - 1));
        if (k > 0) BOOST_TEST(r[0] > mountInMiddleFrame(m, m.walker().legs[k - 1])[0]);
        // Mounted on the segment whose box contains the station, when one does.
        const Leg& leg = m.walker().legs[k];
        const int seg = leg.segment == "rear" ? 0 : leg.segment == "middle" ? 1 : 2;
        BOOST_TEST(std::abs(leg.mount_position[0]) <= 0.5 * m.walker().segments[seg].size[0] + 1e-12);
      }
      // The stations span the base's rear-most to front-most mounts.
      if (pairs > 1) {
        BOOST_TEST(mountInMiddleFrame(m, m.walker().legs[0])[0] ==
                   mountInMiddleFrame(base, base.walker().legs[0])[0], boost::test_tools::tolerance(1e-12));
        BOOST_TEST(mountInMiddleFrame(m, m.walker().legs[pairs - 1])[0] ==
                   mountInMiddleFrame(base, base.walker().legs[1])[0], boost::test_tools::tolerance(1e-12));
      }
      if (legs >= 6) {
        std::set<std::string> segs;
        for (const Leg& leg : m.walker().legs) segs.insert(leg.segment);
        BOOST_TEST(segs.size() == 3u);
      }
    }
  }
  // Names.
  auto legNames = [&](int legs) {
    std::vector<std::string> n;
    const Morphology m = withLegCount(base, legs);
    for (const Leg& leg : m.walker().legs) n.push_back(leg.name);
    return n;
  };
  BOOST_TEST(legNames(2) == (std::vector<std::string>{"MR", "ML"}), boost::test_tools::per_element());
  BOOST_TEST(legNames(6) == (std::vector<std::string>{"RR", "MR", "FR", "FL", "ML", "RL"}),
             boost::test_tools::per_element());
  BOOST_TEST(legNames(8) == (std::vector<std::string>{"P1R", "P2R", "P3R", "P4R", "P4L", "P3L",
                                                      "P2L", "P1L"}),
             boost::test_tools::per_element());
  // The arachnid's fore/aft splay is interpolated along the trunk: the middle pair of
  // six legs points straight out.
  const Morphology six = withLegCount(base, 6);
  BOOST_TEST(six.posture[six.jointIndex("MR_hip_yaw")] == 0.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(six.posture[six.jointIndex("ML_hip_yaw")] == 0.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(six.posture[six.jointIndex("RR_hip_yaw")] == base.posture[base.jointIndex("RR_hip_yaw")]);
  BOOST_TEST(six.posture[six.jointIndex("FL_hip_yaw")] == base.posture[base.jointIndex("FL_hip_yaw")]);
}

BOOST_AUTO_TEST_CASE(with_leg_count_four_reproduces_the_presets) {
  for (const std::string& name : kPresets) {
    BOOST_TEST_CONTEXT(name) {
      const Morphology base = preset(name);
      const Morphology m = withLegCount(base, 4);
      BOOST_TEST(m.jointNames() == kPaperJointNames, boost::test_tools::per_element());
      BOOST_REQUIRE_EQUAL(m.posture.size(), base.posture.size());
      for (std::size_t i = 0; i < m.posture.size(); ++i) CHECK_BITS(m.posture[i], base.posture[i]);
      for (std::size_t i = 0; i < 4; ++i) {
        BOOST_TEST(m.walker().legs[i].segment == base.walker().legs[i].segment);
        for (int a = 0; a < 3; ++a)
          BOOST_TEST(m.walker().legs[i].mount_position[a] == base.walker().legs[i].mount_position[a],
                     boost::test_tools::tolerance(1e-12));
        CHECK_BITS(m.walker().legs[i].mount_yaw, base.walker().legs[i].mount_yaw);
      }
      CHECK_BITS(m.totalMass(), base.totalMass());
    }
  }
}

BOOST_AUTO_TEST_CASE(with_leg_count_rejects_odd_and_small_counts) {
  const Morphology base = preset("mammal");
  for (int legs : {-2, 0, 1, 3, 7, 66}) {
    BOOST_TEST_CONTEXT(legs) {
      try {
        withLegCount(base, legs);
        BOOST_FAIL("accepted " << legs << " legs");
      } catch (const std::invalid_argument& e) {
        BOOST_TEST(std::string(e.what()).find("legs = " + std::to_string(legs) + ":") !=
                   std::string::npos, e.what());
      }
    }
  }
  Morphology broken = base;
  broken.walker().legs[0].links[1].body.mass = -1;
  BOOST_CHECK_THROW(withLegCount(broken, 6), MorphologyError);
  // The feet are the base's: 22 legs (4.62 kg) press one foot in by 0.49 R, 24 legs
  // (5.0 kg) by 0.51 R, beyond the penetration rule's R/2.
  BOOST_TEST(validateMorphology(withLegCount(base, 22)).empty());
  try {
    withLegCount(base, 24);
    BOOST_FAIL("accepted 24 legs on the preset's feet");
  } catch (const MorphologyError& e) {
    BOOST_TEST_REQUIRE(e.issues().size() == 1u, e.what());
    BOOST_TEST(e.issues()[0].path == "/foot/radius", e.what());
  }
}
