// Morphology: the walker's semantic rules, stage 2 of its validation (morphology_read.cpp's
// top describes both stages).
#include <walker/model/morphology.hpp>

#include <walker/core/json_reader.hpp>
#include <walker/model/json_model.hpp>
#include <walker/model/morphology_internal.hpp>
#include <walker/model/robot_file.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace walker::model {

namespace {

using json::childPath;
using json::text;
using namespace detail;

/// Applies the walker's rules to a Morphology; skips rules on tainted inputs (see top).
class Validator : public Rules {
 public:
  using Rules::Rules;

  /// Axis, limits and actuator limits of a joint whose JSON object is at `path`.
  void joint(const std::string& path, const JointSpec& j) {
    unitAxis(childPath(path, "axis"), j.axis);
    jointLimits(childPath(path, "limits"), j.lower, j.upper, limits::kMaxAngle, "rad: 2 pi");
    actuator(path, j);
  }

  std::vector<MorphologyIssue> run(const Morphology& m) {
    if (m.schema_version != 1) report("/schema_version", std::to_string(m.schema_version), "1");
    name("/name", m.name);
    utf8("/description", m.description);
    segments(m);
    trunkJoints(m);
    legs(m);
    positive("/foot/radius", m.walker().foot_radius, limits::kMaxLength, "m");
    std::vector<std::string> limitsPaths;
    for (std::size_t i = 0; i < m.posture.size(); ++i) limitsPaths.push_back(limitsPath(m, i));
    posture(m.posture, m.joints(), limitsPaths);
    contact(m.contact);
    within("/ground/height", m.ground.height, limits::kMaxGroundHeight, "m");
    const bool massUsable = massesUsable(m);
    totalMass(m.totalMass(), massUsable);
    if (massUsable)
      footPenetration("/foot/radius", m.walker().foot_radius, m.totalMass(), m.contact.stiffness);
    return std::move(issues());
  }

 private:
  void segments(const Morphology& m) {
    for (std::size_t i = 0; i < m.walker().segments.size(); ++i) {
      const TrunkSegment& seg = m.walker().segments[i];
      const std::string path = childPath("/trunk/segments", kSegmentNames[i]);
      if (seg.name != kSegmentNames[i])
        report(childPath(path, "name"), text(seg.name),
               text(kSegmentNames[i]) + " (the segments are rear, middle, front in that order)");
      if (finite(childPath(path, "size"), seg.size))
        for (std::size_t k = 0; k < 3; ++k)
          positive(childPath(childPath(path, "size"), k), seg.size[k], limits::kMaxLength, "m");
      body(path, seg.body);
    }
  }

  void trunkJoints(const Morphology& m) {
    for (std::size_t k = 0; k < m.walker().trunk_joints.size(); ++k) {
      const TrunkJoint& tj = m.walker().trunk_joints[k];
      const std::string path = childPath("/trunk/joints", k);
      name(childPath(path, "name"), tj.joint.name);
      if (tj.child != kTrunkChildren[k])
        report(childPath(path, "child"), text(tj.child),
               text(kTrunkChildren[k]) +
                   " (trunk joint 0 carries the rear segment, joint 1 the front)");
      position(childPath(path, "parent_point"), tj.parent_point);
      position(childPath(path, "child_point"), tj.child_point);
      joint(path, tj.joint);
    }
  }

  void legs(const Morphology& m) {
    if (m.walker().legs.size() < 2)
      report("/legs", "<" + std::to_string(m.walker().legs.size()) + " legs>", "at least 2 legs");
    if (m.walker().legs.size() > static_cast<std::size_t>(limits::kMaxLegs))
      report("/legs", "<" + std::to_string(m.walker().legs.size()) + " legs>",
             "at most " + std::to_string(limits::kMaxLegs) + " legs");
    for (std::size_t i = 0; i < m.walker().legs.size(); ++i) {
      const Leg& leg = m.walker().legs[i];
      const std::string path = childPath("/legs", i);
      const std::string namePath = childPath(path, "name");
      name(namePath, leg.name);
      for (std::size_t o = 0; o < i; ++o)
        if (m.walker().legs[o].name == leg.name && !leg.name.empty()) {
          const std::string other = childPath(childPath("/legs", o), "name");
          report(namePath, text(leg.name), "a unique leg name (" + other + " has it too)", {other});
          break;
        }
      if (std::find(kSegmentNames.begin(), kSegmentNames.end(), leg.segment) == kSegmentNames.end())
        report(childPath(path, "segment"), text(leg.segment),
               "one of \"rear\", \"middle\", \"front\"");
      position(childPath(childPath(path, "mount"), "position"), leg.mount_position);
      within(childPath(childPath(path, "mount"), "yaw"), leg.mount_yaw, limits::kMaxAngle,
             "rad: 2 pi");
      for (std::size_t k = 0; k < 3; ++k) {
        const std::string jointPath = childPath(path, kLegJointKeys[k]);
        const std::string derived = legJointName(leg.name, k);
        // Only a Morphology built in code can get this wrong: the loader derives it.
        if (leg.joints[k].name != derived)
          report(childPath(jointPath, "name"), text(leg.joints[k].name),
                 text(derived) + " (leg joint names are derived from the leg name)", {namePath});
        joint(jointPath, leg.joints[k]);
      }
      for (std::size_t k = 0; k < 3; ++k) {
        const std::string linkPath = childPath(path, kLinkKeys[k]);
        positive(childPath(linkPath, "length"), leg.links[k].length, limits::kMaxLength, "m");
        positive(childPath(linkPath, "radius"), leg.links[k].radius, limits::kMaxLength, "m");
        body(linkPath, leg.links[k].body);
      }
    }
    // Trunk joint names against every other joint name (leg joint names cannot clash
    // with each other unless their legs' names do, which is reported above).
    const std::vector<std::string> names = m.jointNames();
    const std::vector<std::string> namePaths = jointNamePaths(m);
    for (std::size_t i = 3 * m.walker().legs.size(); i < names.size(); ++i)
      for (std::size_t o = 0; o < i; ++o)
        if (names[o] == names[i] && !names[i].empty()) {
          report(namePaths[i], text(names[i]),
                 "a unique joint name (the joint named by " + namePaths[o] + " has it too)",
                 {namePaths[o]});
          break;
        }
  }

  /// JSON path of joint i's limits (paper order).
  static std::string limitsPath(const Morphology& m, std::size_t i) {
    const std::size_t legJoints = 3 * m.walker().legs.size();
    const std::string joint = i < legJoints
                                  ? childPath(childPath("/legs", i / 3), kLegJointKeys[i % 3])
                                  : childPath("/trunk/joints", i - legJoints);
    return childPath(joint, "limits");
  }

  /// Whether every body's mass is in range, so that the total mass means something (it is
  /// checked against kMaxTotalMass: each body's bound alone allows 64 legs x 3 links x
  /// 1000 kg).
  static bool massesUsable(const Morphology& m) {
    auto usable = [](const BodySpec& b) { return b.mass > 0 && b.mass <= limits::kMaxBodyMass; };
    for (const TrunkSegment& seg : m.walker().segments)
      if (!usable(seg.body)) return false;
    for (const Leg& leg : m.walker().legs)
      for (const Link& link : leg.links)
        if (!usable(link.body)) return false;
    return true;
  }
};

}  // namespace

std::vector<MorphologyIssue> detail::validateWalker(const Morphology& m, const json::ReadLog* log) {
  return Validator(log).run(m);
}

std::vector<MorphologyIssue> validateMorphology(const Morphology& m) {
  return m.isRobot() ? validateRobot(m, nullptr) : Validator(nullptr).run(m);
}

}  // namespace walker::model
