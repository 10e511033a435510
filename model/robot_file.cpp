// The "robot" kind of model file.  Layout (schema_version 1; every key is required unless
// marked optional, unknown keys are errors; SI units, angles in rad):
//
//   {"schema_version": 1, "kind": "robot", "name": "<non-empty>", "description": "<text>",
//    "bodies": [                          // the first floats; every parent before its children
//      {"name": "base", "mass": kg, "com": [x, y, z],
//       "inertia": {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"}},   // about the com, body axes
//      {"name": "FL_thigh", "mass": ..., "com": ..., "inertia": ...,
//       "joint": {"name": "FL_hip", "type": "revolute" | "continuous" | "prismatic",
//                 "parent": "<a body listed before this one>",
//                 "origin": {"xyz": [x, y, z], "rpy": [roll, pitch, yaw]},  // J in the parent
//                 optional "child_origin": {"xyz": ..., "rpy": ...},       // J in this body
//                 "axis": [x, y, z],                         // in J; normalised on load
//                 "limits": [lower, upper],                  // not for a continuous joint
//                 "torque_limit": N m (prismatic: N), "speed_limit": rad/s (prismatic: m/s),
//                 optional "stop": {"stiffness": N m/rad, "dissipation": s/rad}}},  // the
//                 // stops at the limits, either key optional (model/robot.hpp JointSpec)
//       optional "shapes": [{"kind": "box", "size": [x, y, z]}   // drawn only (animate,
//                           | {"kind": "cylinder", "radius": m, "length": m}   // URDF
//                           | {"kind": "sphere", "radius": m},  // export), at most 64,
//                           each with an optional "origin" (a cylinder along its z)]},
//      ...],
//    "joint_order": ["FL_hip", ...],      // the joint numbering: every joint exactly once
//    "feet": [{"name": "FL", "body": "<a body>", "centre": [x, y, z], "radius": m}, ...],
//    "posture": {"FL_hip": value, ...},   // every joint by name, nothing else
//    "contact": {...}, "ground": {...}}   // as in a walker file
//
// The frames are model/robot.hpp's: the body frame of a body on a joint is the joint frame J
// (unless child_origin says otherwise), as in URDF.
//
// The rules are the walker morphology's (model/json_model.hpp's Rules, the ranges of
// morphology.hpp's limits): the robot's, bodies', joints' and feet's names are safe names;
// coordinates (origins, centres of mass, foot centres) within ±10 m, rpy within ±2π,
// revolute limits within ±4π (limits::kMaxRevoluteLimit: multi-turn drives, as ANYmal's),
// a prismatic joint's travel within ±10 m, masses, inertias, actuator
// limits, contact and ground as for the walker; at most limits::kMaxBodies bodies and feet
// (refused before they are read); every foot carries the whole weight with a Hertz
// penetration below limits::kMaxFootPenetration of its radius.
#include <walker/model/robot_file.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <walker/model/json_model.hpp>

namespace walker::model::detail {
namespace {

using json::childPath;
using json::Json;
using json::ObjectReader;
using json::ReadLog;
using json::text;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxShapesPerBody = 64;

bool isIdentity(const Origin& o) {
  return o.xyz == Vec3{0, 0, 0} && o.rpy == Vec3{0, 0, 0};
}

void readOrigin(ObjectReader& r, const std::string& key, Origin& o) {
  ObjectReader x = r.object(key);
  x.vec3("xyz", o.xyz);
  x.vec3("rpy", o.rpy);
}

void readJoint(ObjectReader& body, const std::vector<RobotBody>& earlier, RobotBody& b) {
  ObjectReader r = body.object("joint");
  RobotJoint& j = b.joint;
  r.string("name", j.spec.name);
  std::string type;
  r.string("type", type);
  bool typeKnown = false;
  if (!r.log().isTainted(r.path("type"))) try {
      j.type = parseJointType(type);
      typeKnown = true;
    } catch (const std::invalid_argument&) {
      r.log().report(r.path("type"), text(type), "\"revolute\", \"continuous\" or \"prismatic\"");
    }
  std::string parent;
  r.string("parent", parent);
  if (!r.log().isTainted(r.path("parent"))) {
    std::vector<std::string> names;
    for (const RobotBody& e : earlier) names.push_back(e.name);
    const auto it = std::find(names.begin(), names.end(), parent);
    if (it == names.end() || parent.empty())
      r.log().report(r.path("parent"), text(parent),
                     "the name of a body listed before this one (" + joinQuoted(names) + ")");
    else
      b.parent = static_cast<int>(it - names.begin());
  }
  readOrigin(r, "origin", j.parent_frame);
  if (r.has("child_origin")) readOrigin(r, "child_origin", j.child_frame);
  r.vec3("axis", j.spec.axis);
  if (typeKnown && j.type == JointType::continuous) {
    if (r.has("limits"))
      r.log().report(r.path("limits"), "<present>", "no limits: a continuous joint turns freely");
    j.spec.lower = -kInf;
    j.spec.upper = kInf;
  } else if (typeKnown || r.has("limits")) {
    r.limits("limits", j.spec.lower, j.spec.upper);
  }
  readActuator(r, j.spec);
}

/// A body's optional "shapes": [{"kind": "box", "size": [x, y, z]} | {"kind": "cylinder",
/// "radius": r, "length": l} | {"kind": "sphere", "radius": r}, each with an optional
/// "origin" (the shape frame in the body frame; a cylinder lies along its z)].
void readShapes(ObjectReader& body, std::vector<BodyShape>& shapes) {
  if (!body.has("shapes")) return;
  const Json* list = body.array("shapes", "an array of shapes");
  if (!list) return;
  if (list->size() > kMaxShapesPerBody) {
    body.log().report(body.path("shapes"), "<" + std::to_string(list->size()) + " shapes>",
                      "at most " + std::to_string(kMaxShapesPerBody) + " shapes per body");
    return;
  }
  for (std::size_t i = 0; i < list->size(); ++i) {
    ObjectReader r(&(*list)[i], childPath(body.path("shapes"), i), body.log());
    BodyShape s;
    std::string kind;
    r.string("kind", kind);
    if (r.log().isTainted(r.path("kind"))) continue;
    try {
      s.kind = enumParse<ShapeKind>(kind);
    } catch (const std::invalid_argument&) {
      r.log().report(r.path("kind"), text(kind), "\"box\", \"cylinder\" or \"sphere\"");
      continue;
    }
    if (s.kind == ShapeKind::box) {
      r.vec3("size", s.size);
    } else {
      r.number("radius", s.radius);
      if (s.kind == ShapeKind::cylinder) r.number("length", s.length);
    }
    if (r.has("origin")) readOrigin(r, "origin", s.origin);
    shapes.push_back(s);
  }
}

void readBodies(ObjectReader& root, Robot& robot) {
  const Json* bodies = root.array("bodies", "an array of bodies");
  if (!bodies) return;
  if (bodies->size() > static_cast<std::size_t>(limits::kMaxBodies)) {
    // Refused before anything is read: each body looks its parent up among the earlier.
    root.log().report(root.path("bodies"), "<" + std::to_string(bodies->size()) + " bodies>",
                      "at most " + std::to_string(limits::kMaxBodies) + " bodies (" +
                          std::to_string(limits::kMaxJoints) + " joints)");
    return;
  }
  for (std::size_t i = 0; i < bodies->size(); ++i) {
    ObjectReader r(&(*bodies)[i], childPath(root.path("bodies"), i), root.log());
    RobotBody b;
    r.string("name", b.name);
    readBody(r, b.inertial);
    readShapes(r, b.shapes);
    if (i > 0)
      readJoint(r, robot.bodies, b);
    else if (r.has("joint"))
      r.log().report(r.path("joint"), "<present>", "no joint: the first body floats");
    normaliseAxis(b.joint.spec.axis);
    robot.bodies.push_back(std::move(b));
  }
}

/// Whether every joint name was read (so that names can be looked up).
bool jointNamesKnown(const ReadLog& log, const Robot& robot) {
  if (log.isTainted("/bodies")) return false;
  for (std::size_t i = 1; i < robot.bodies.size(); ++i) {
    const std::string path = childPath(childPath(childPath("/bodies", i), "joint"), "name");
    if (log.isTainted(path) || robot.bodies[i].joint.spec.name.empty()) return false;
  }
  return true;
}

void readJointOrder(ObjectReader& root, Robot& robot, bool namesKnown) {
  const Json* order = root.array("joint_order", "an array of joint names (the joint numbering)");
  if (!order) return;
  const std::string path = root.path("joint_order");
  ReadLog& log = root.log();
  if (!namesKnown) {
    log.taint(path);
    return;
  }
  std::map<std::string, int> bodyOf;
  std::vector<std::string> names;
  for (std::size_t i = 1; i < robot.bodies.size(); ++i) {
    bodyOf[robot.bodies[i].joint.spec.name] = static_cast<int>(i);
    names.push_back(robot.bodies[i].joint.spec.name);
  }
  for (std::size_t k = 0; k < order->size(); ++k) {
    const Json& v = (*order)[k];
    const auto it = v.is_string() ? bodyOf.find(v.get<std::string>()) : bodyOf.end();
    if (it == bodyOf.end()) {
      log.report(childPath(path, k), text(v), "the name of a joint (" + joinQuoted(names) + ")");
    } else if (std::count(robot.joint_bodies.begin(), robot.joint_bodies.end(), it->second)) {
      log.report(childPath(path, k), text(v), "each joint once (it is listed before)");
    } else {
      robot.joint_bodies.push_back(it->second);
    }
  }
  if (log.isTainted(path)) return;
  std::vector<std::string> missing;
  for (const auto& [name, body] : bodyOf)
    if (!std::count(robot.joint_bodies.begin(), robot.joint_bodies.end(), body))
      missing.push_back(name);
  if (!missing.empty())
    log.report(path, text(*order), "every joint once (missing: " + joinQuoted(missing) + ")");
}

void readFeet(ObjectReader& root, Robot& robot) {
  const Json* feet = root.array("feet", "an array of feet");
  if (!feet) return;
  if (feet->size() > static_cast<std::size_t>(limits::kMaxBodies)) {
    root.log().report(root.path("feet"), "<" + std::to_string(feet->size()) + " feet>",
                      "at most " + std::to_string(limits::kMaxBodies) + " feet");
    return;
  }
  std::vector<std::string> names;
  for (const RobotBody& b : robot.bodies) names.push_back(b.name);
  for (std::size_t i = 0; i < feet->size(); ++i) {
    ObjectReader r(&(*feet)[i], childPath(root.path("feet"), i), root.log());
    RobotFoot f;
    r.string("name", f.name);
    std::string body;
    r.string("body", body);
    if (!r.log().isTainted(r.path("body")) && !r.log().isTainted("/bodies")) {
      const auto it = std::find(names.begin(), names.end(), body);
      if (it == names.end() || body.empty())
        r.log().report(r.path("body"), text(body), "the name of a body (" + joinQuoted(names) + ")");
      else
        f.body = static_cast<int>(it - names.begin());
    }
    r.vec3("centre", f.centre);
    r.number("radius", f.radius);
    robot.feet.push_back(std::move(f));
  }
}

Json originJson(const Origin& o) {
  return {{"xyz", toJsonValue(o.xyz)}, {"rpy", toJsonValue(o.rpy)}};
}

/// The rules of a robot file.
class RobotRules : public Rules {
 public:
  using Rules::Rules;

  std::vector<JsonIssue> run(const Morphology& m) {
    if (m.schema_version != 1) report("/schema_version", std::to_string(m.schema_version), "1");
    name("/name", m.name);
    utf8("/description", m.description);
    const Robot& r = m.robot();
    if (r.bodies.size() < 2)
      report("/bodies", "<" + std::to_string(r.bodies.size()) + " bodies>",
             "at least 2 bodies: the floating base and one on a joint");
    if (r.bodies.size() > static_cast<std::size_t>(limits::kMaxBodies))
      report("/bodies", "<" + std::to_string(r.bodies.size()) + " bodies>",
             "at most " + std::to_string(limits::kMaxBodies) + " bodies (" +
                 std::to_string(limits::kMaxJoints) + " joints)");
    for (std::size_t i = 0; i < r.bodies.size(); ++i) bodyRules(r, i);
    const bool orderValid = jointOrder(r);
    feet(r);
    if (orderValid) {
      std::vector<std::string> limitsPaths;
      for (int b : r.joint_bodies) limitsPaths.push_back(jointPath(b) + "/limits");
      posture(m.posture, m.joints(), limitsPaths);
    }
    contact(m.contact);
    within("/ground/height", m.ground.height, limits::kMaxGroundHeight, "m");
    bool massUsable = !r.bodies.empty();
    for (const RobotBody& b : r.bodies)
      massUsable = massUsable && b.inertial.mass > 0 && b.inertial.mass <= limits::kMaxBodyMass;
    totalMass(r.totalMass(), massUsable);
    if (massUsable)
      for (std::size_t i = 0; i < r.feet.size(); ++i)
        footPenetration(childPath(childPath("/feet", i), "radius"), r.feet[i].radius, r.totalMass(),
                        m.contact.stiffness);
    return std::move(issues());
  }

 private:
  static std::string bodyPath(std::size_t i) { return childPath("/bodies", i); }
  static std::string jointPath(std::size_t i) { return childPath(bodyPath(i), "joint"); }

  void bodyRules(const Robot& r, std::size_t i) {
    const RobotBody& b = r.bodies[i];
    const std::string path = bodyPath(i);
    name(childPath(path, "name"), b.name);
    for (std::size_t o = 0; o < i; ++o)
      if (r.bodies[o].name == b.name && !b.name.empty()) {
        report(childPath(path, "name"), text(b.name),
               "a unique body name (" + childPath(bodyPath(o), "name") + " has it too)");
        break;
      }
    body(path, b.inertial);
    for (std::size_t k = 0; k < b.shapes.size(); ++k) {
      const BodyShape& s = b.shapes[k];
      const std::string sp = childPath(childPath(path, "shapes"), k);
      if (s.kind == ShapeKind::box) {
        for (int a = 0; a < 3; ++a)
          positive(childPath(childPath(sp, "size"), static_cast<std::size_t>(a)), s.size[a],
                   limits::kMaxLength, "m");
      } else {
        positive(childPath(sp, "radius"), s.radius, limits::kMaxLength, "m");
        if (s.kind == ShapeKind::cylinder)
          positive(childPath(sp, "length"), s.length, limits::kMaxLength, "m");
      }
      origin(childPath(sp, "origin"), s.origin);
    }
    if (i == 0) {
      if (b.parent != -1)
        report(childPath(path, "joint"), "<parent " + std::to_string(b.parent) + ">",
               "no joint: the first body floats");
      return;
    }
    const std::string jp = jointPath(i);
    if (!(b.parent >= 0 && static_cast<std::size_t>(b.parent) < i))
      report(childPath(jp, "parent"), "<body " + std::to_string(b.parent) + ">",
             "a body listed before this one");
    const RobotJoint& j = b.joint;
    name(childPath(jp, "name"), j.spec.name);
    for (std::size_t o = 1; o < i; ++o)
      if (r.bodies[o].joint.spec.name == j.spec.name && !j.spec.name.empty()) {
        report(childPath(jp, "name"), text(j.spec.name),
               "a unique joint name (" + childPath(jointPath(o), "name") + " has it too)");
        break;
      }
    origin(childPath(jp, "origin"), j.parent_frame);
    origin(childPath(jp, "child_origin"), j.child_frame);
    unitAxis(childPath(jp, "axis"), j.spec.axis);
    if (j.type == JointType::continuous) {
      if (!(j.spec.lower == -kInf && j.spec.upper == kInf))
        report(childPath(jp, "limits"), "[" + text(j.spec.lower) + "," + text(j.spec.upper) + "]",
               "no limits (-inf, inf): a continuous joint turns freely");
    } else if (j.type == JointType::prismatic) {
      jointLimits(childPath(jp, "limits"), j.spec.lower, j.spec.upper, limits::kMaxLength,
                  "m: a prismatic joint's travel");
    } else {
      jointLimits(childPath(jp, "limits"), j.spec.lower, j.spec.upper, limits::kMaxRevoluteLimit,
                  "rad: 4 pi");
    }
    actuator(jp, j.spec);
  }

  bool jointOrder(const Robot& r) {
    std::vector<int> seen(r.bodies.size(), 0);
    bool ok = r.joint_bodies.size() + 1 == r.bodies.size();
    for (int b : r.joint_bodies) {
      if (b < 1 || static_cast<std::size_t>(b) >= r.bodies.size() || seen[b]++) ok = false;
    }
    if (!ok) {
      std::string v;
      for (int b : r.joint_bodies) v += (v.empty() ? "" : ",") + std::to_string(b);
      report("/joint_order", "<bodies " + v + ">", "every joint exactly once");
    }
    return ok && !tainted("/joint_order");
  }

  void feet(const Robot& r) {
    if (r.feet.empty()) report("/feet", "[]", "at least one foot");
    if (r.feet.size() > static_cast<std::size_t>(limits::kMaxBodies))
      report("/feet", "<" + std::to_string(r.feet.size()) + " feet>",
             "at most " + std::to_string(limits::kMaxBodies) + " feet");
    for (std::size_t i = 0; i < r.feet.size(); ++i) {
      const RobotFoot& f = r.feet[i];
      const std::string path = childPath("/feet", i);
      name(childPath(path, "name"), f.name);
      for (std::size_t o = 0; o < i; ++o)
        if (r.feet[o].name == f.name && !f.name.empty()) {
          report(childPath(path, "name"), text(f.name),
                 "a unique foot name (" + childPath(childPath("/feet", o), "name") + " has it too)");
          break;
        }
      if (!(f.body >= 0 && static_cast<std::size_t>(f.body) < r.bodies.size()))
        report(childPath(path, "body"), "<body " + std::to_string(f.body) + ">", "a body",
               {"/bodies"});
      position(childPath(path, "centre"), f.centre);
      positive(childPath(path, "radius"), f.radius, limits::kMaxLength, "m");
    }
  }
};

}  // namespace

void readRobot(ObjectReader& root, Morphology& m) {
  Robot robot;
  readBodies(root, robot);
  const bool namesKnown = jointNamesKnown(root.log(), robot);
  readJointOrder(root, robot, namesKnown);
  readFeet(root, robot);
  m.body = std::move(robot);
  readPosture(root, m.robot().jointNames(),
              namesKnown && !root.log().isTainted("/joint_order"), m.posture);
}

std::vector<JsonIssue> validateRobot(const Morphology& m, const ReadLog* log) {
  return RobotRules(log).run(m);
}

void writeRobot(Json& j, const Morphology& m) {
  const Robot& r = m.robot();
  Json bodies = Json::array();
  for (std::size_t i = 0; i < r.bodies.size(); ++i) {
    const RobotBody& b = r.bodies[i];
    Json body = Json::object();
    body["name"] = b.name;
    writeBody(body, b.inertial);
    if (!b.shapes.empty()) {
      Json shapes = Json::array();
      for (const BodyShape& s : b.shapes) {
        Json shape = {{"kind", toString(s.kind)}};
        if (s.kind == ShapeKind::box) {
          shape["size"] = toJsonValue(s.size);
        } else {
          shape["radius"] = s.radius;
          if (s.kind == ShapeKind::cylinder) shape["length"] = s.length;
        }
        if (!isIdentity(s.origin)) shape["origin"] = originJson(s.origin);
        shapes.push_back(shape);
      }
      body["shapes"] = shapes;
    }
    if (i > 0) {
      const RobotJoint& rj = b.joint;
      Json joint = Json::object();
      joint["name"] = rj.spec.name;
      joint["type"] = toString(rj.type);
      joint["parent"] = r.bodies.at(b.parent).name;
      joint["origin"] = originJson(rj.parent_frame);
      if (!isIdentity(rj.child_frame)) joint["child_origin"] = originJson(rj.child_frame);
      joint["axis"] = toJsonValue(rj.spec.axis);
      if (rj.type != JointType::continuous)
        joint["limits"] = Json::array({rj.spec.lower, rj.spec.upper});
      writeActuator(joint, rj.spec);
      body["joint"] = joint;
    }
    bodies.push_back(body);
  }
  j["bodies"] = bodies;
  j["joint_order"] = r.jointNames();
  Json feet = Json::array();
  for (const RobotFoot& f : r.feet)
    feet.push_back({{"name", f.name},
                    {"body", r.bodies.at(f.body).name},
                    {"centre", toJsonValue(f.centre)},
                    {"radius", f.radius}});
  j["feet"] = feet;
  j["posture"] = postureJson(r.jointNames(), m.posture);
}

}  // namespace walker::model::detail
