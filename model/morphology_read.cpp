// Morphology: reading JSON (the other jobs: morphology_internal.hpp).
//
// JSON layout, schema_version 1 (every key is required, unknown keys are errors;
// lengths in m, masses in kg, angles in rad, inertias in kg m^2):
//
//   {"schema_version": 1, "name": "<non-empty>", "description": "<text>",
//    "trunk": {
//      "segments": {                          // exactly rear, middle, front
//        "rear": {"size": [x, y, z],          // display box, centred on the frame origin
//                 "mass": m, "com": [x, y, z],
//                 "inertia": {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"}},
//        "middle": {...}, "front": {...}},
//      "joints": [                            // exactly two: child "rear", then "front"
//        {"name": "trunk_rear", "child": "rear",
//         "parent_point": [x, y, z],          // in the middle segment frame
//         "child_point": [x, y, z],           // in the child segment frame
//         "axis": [x, y, z], "limits": [lower, upper],
//         "torque_limit": N m, "speed_limit": rad/s},
//        {"name": "trunk_front", "child": "front", ...}]},
//    "legs": [                                // at least two, paper order
//      {"name": "RR", "segment": "rear",      // rear, middle or front
//       "mount": {"position": [x, y, z], "yaw": rad},
//       "hip_yaw":   {"axis", "limits", "torque_limit", "speed_limit"},
//       "hip_pitch": {...}, "knee": {...},
//       "coxa":  {"length", "radius", "mass", "com", "inertia"},
//       "femur": {...}, "tibia": {...}}, ...],
//    "foot": {"radius": m},
//    "posture": {"RR_hip_yaw": rad, ...},     // every joint by name, nothing else
//    "contact": {"stiffness": Pa, "dissipation": s/m, "static_friction",
//                "dynamic_friction", "viscous_friction": s/m,
//                "transition_velocity": m/s},
//    "ground": {"height": m}}
//
// Notes on the layout:
//  - Leg joint names are not stored: they are derived, "<leg>_hip_yaw" etc.
//  - Every joint (trunk and leg) may carry an optional "stop": {"stiffness": N m/rad,
//    "dissipation": s/rad}, its mechanical stops at the limits, either key optional
//    (absent: 100 per radian times torque_limit, and 1 s/rad; model/robot.hpp JointSpec).
//  - "ixy", "ixz", "iyz" are the off-diagonal elements of the inertia matrix (the
//    negated products of inertia), as in URDF and Simbody.
//  - The hip-yaw axis is expressed in the leg's mount frame (the segment frame turned by
//    mount.yaw about z), the hip-pitch axis in the coxa frame, the knee axis in the
//    femur frame, a trunk joint axis in the middle segment frame.
//  - Axes need not be unit vectors in the file: the loader normalises them (a vector
//    already of unit length within kUnitAxisTolerance is kept bit for bit, so that
//    toJson/parseMorphology round trips exactly).  A Morphology built in code must
//    hold unit axes.
//
// Limits (morphology.hpp, namespace limits): at most 64 legs; body masses in (0, 1000] kg
// and 10 t in all; sizes, lengths and radii in (0, 10] m and coordinates (com, mount
// positions, trunk joint points) within ±10 m; inertia components within
// ±mass × (10 m)²; |ground height| <= 1000 m; joint limits and mount yaw within ±2π;
// torque limits <= 1e5 N m, speed limits <= 1e4 rad/s; contact stiffness <= 1e13 Pa,
// dissipation and viscous friction <= 1e4 s/m, friction coefficients <= 10, transition
// velocity <= 100 m/s.  Names are safe names (core/safe_name.hpp).  The foot radius and the
// contact stiffness must hold the whole weight on one foot with a static Hertz penetration
// below limits::kMaxFootPenetration (0.5) of the radius.
//
// Validation runs in two stages that share one list of issues:
//  1. Reading (JSON -> Morphology): syntax, missing / unknown keys, wrong types.
//     Every path with such a problem is "tainted".
//  2. The semantic rules (morphology_validate.cpp, behind validateMorphology) check the
//     struct and name each problem by the JSON path of the offending value.  A rule
//     whose inputs are at or below a tainted path is skipped, so a missing or
//     mistyped value is reported once, not again as, say, "mass 0 is not > 0".
#include <walker/model/morphology.hpp>

#include <walker/core/json_reader.hpp>
#include <walker/model/json_model.hpp>
#include <walker/model/morphology_internal.hpp>
#include <walker/model/robot_file.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace walker::model {

namespace {

using json::Json;
using json::ObjectReader;
using json::ReadLog;
using json::childPath;
using json::text;
using namespace detail;

// ---------------------------------------------------------------------------------
// Stage 1: reading JSON into a Morphology

/// The axis, limits and actuator keys shared by leg and trunk joints.
void readJointSpec(ObjectReader& r, JointSpec& joint) {
  r.vec3("axis", joint.axis);
  r.limits("limits", joint.lower, joint.upper);
  readActuator(r, joint);
}

void readTrunk(ObjectReader& root, Morphology& m) {
  ObjectReader trunk = root.object("trunk");
  {
    ObjectReader segments = trunk.object("segments");
    for (std::size_t i = 0; i < m.walker().segments.size(); ++i) {
      TrunkSegment& seg = m.walker().segments[i];
      seg.name = kSegmentNames[i];
      ObjectReader r = segments.object(seg.name);
      r.vec3("size", seg.size);
      readBody(r, seg.body);
    }
  }
  constexpr const char* expected = "an array of 2 trunk joints (rear, front)";
  const Json* joints = trunk.array("joints", expected);
  if (!joints) return;
  const std::string path = trunk.path("joints");
  if (joints->size() != m.walker().trunk_joints.size()) root.log().report(path, text(*joints), expected);
  for (std::size_t k = 0; k < std::min(joints->size(), m.walker().trunk_joints.size()); ++k) {
    TrunkJoint& tj = m.walker().trunk_joints[k];
    ObjectReader r(&(*joints)[k], childPath(path, k), root.log());
    r.string("name", tj.joint.name);
    r.string("child", tj.child);
    r.vec3("parent_point", tj.parent_point);
    r.vec3("child_point", tj.child_point);
    readJointSpec(r, tj.joint);
  }
}

void readLeg(ObjectReader& r, Leg& leg) {
  r.string("name", leg.name);
  r.string("segment", leg.segment);
  {
    ObjectReader mount = r.object("mount");
    mount.vec3("position", leg.mount_position);
    mount.number("yaw", leg.mount_yaw);
  }
  for (std::size_t k = 0; k < leg.joints.size(); ++k) {
    leg.joints[k].name = legJointName(leg.name, k);
    ObjectReader j = r.object(kLegJointKeys[k]);
    readJointSpec(j, leg.joints[k]);
  }
  for (std::size_t k = 0; k < leg.links.size(); ++k) {
    ObjectReader l = r.object(kLinkKeys[k]);
    l.number("length", leg.links[k].length);
    l.number("radius", leg.links[k].radius);
    readBody(l, leg.links[k].body);
  }
}

void readLegs(ObjectReader& root, Morphology& m) {
  const Json* legs = root.array("legs", "an array of legs");
  if (!legs) return;
  for (std::size_t i = 0; i < legs->size(); ++i) {
    ObjectReader r(&(*legs)[i], childPath(root.path("legs"), i), root.log());
    m.walker().legs.emplace_back();
    readLeg(r, m.walker().legs.back());
  }
}

}  // namespace

std::vector<std::string> detail::jointNamePaths(const Morphology& m) {
  std::vector<std::string> paths;
  for (std::size_t i = 0; i < m.walker().legs.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) paths.push_back(childPath(childPath("/legs", i), "name"));
  for (std::size_t k = 0; k < m.walker().trunk_joints.size(); ++k)
    paths.push_back(childPath(childPath("/trunk/joints", k), "name"));
  return paths;
}

/// The posture object, mapped onto paper order.  Needs the joint names, so it is read

namespace {

/// look wrong; the bad name is reported).
void readWalkerPosture(ObjectReader& root, Morphology& m) {
  const ReadLog& log = root.log();
  bool namesKnown = !log.isTainted("/legs");
  for (const std::string& p : jointNamePaths(m)) namesKnown = namesKnown && !log.isTainted(p);
  for (const Leg& leg : m.walker().legs) namesKnown = namesKnown && !leg.name.empty();
  for (const TrunkJoint& tj : m.walker().trunk_joints) namesKnown = namesKnown && !tj.joint.name.empty();
  readPosture(root, m.jointNames(), namesKnown, m.posture);
}

Morphology readMorphology(const Json& json, ReadLog& log) {
  Morphology m;
  ObjectReader root(&json, "", log);
  if (!json.is_object()) return m;
  root.integer("schema_version", m.schema_version);
  std::string kind = "walker";
  if (root.has("kind")) {
    root.string("kind", kind);
    if (kind != "walker" && kind != "robot")
      log.report("/kind", text(kind), "\"walker\" (the default) or \"robot\"");
  }
  root.string("name", m.name);
  root.string("description", m.description);
  if (kind == "robot") {
    readRobot(root, m);
    readContact(root, m.contact);
    readGround(root, m.ground);
    return m;
  }
  readTrunk(root, m);
  readLegs(root, m);
  {
    ObjectReader foot = root.object("foot");
    foot.number("radius", m.walker().foot_radius);
  }
  readContact(root, m.contact);
  readGround(root, m.ground);
  readWalkerPosture(root, m);
  return m;
}

/// Scales every finite, non-zero axis that is not already of unit length to unit length
/// (a robot's are, as robot_file.cpp reads them).
void normaliseAxes(Morphology& m) {
  if (m.isRobot()) return;
  for (Leg& leg : m.walker().legs)
    for (JointSpec& j : leg.joints) normaliseAxis(j.axis);
  for (TrunkJoint& tj : m.walker().trunk_joints) normaliseAxis(tj.joint.axis);
}

}  // namespace

Morphology parseMorphology(const std::string& json_text, const std::string& source) {
  Json json;
  if (auto problem = json::parse(json_text, json)) throw MorphologyError(source, {*problem});
  ReadLog log;
  Morphology m = readMorphology(json, log);
  normaliseAxes(m);
  std::vector<MorphologyIssue> issues = std::move(log.issues());
  for (MorphologyIssue& issue : m.isRobot() ? validateRobot(m, &log) : validateWalker(m, &log))
    issues.push_back(std::move(issue));
  if (!issues.empty()) throw MorphologyError(source, std::move(issues));
  return m;
}

Morphology loadMorphologyFile(const std::string& path) {
  std::string content;
  if (auto problem = json::readFile(path, "a readable morphology JSON file", content))
    throw MorphologyError(path, {*problem});
  return parseMorphology(content, path);
}

}  // namespace walker::model
