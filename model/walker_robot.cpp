// The walker's morphology compiled into the general Robot description (toRobot), so that
// the Simbody builder has one input.
#include <stdexcept>

#include <walker/model/morphology.hpp>

namespace walker::model {

Robot toRobot(const Morphology& m) {
  if (m.isRobot()) return m.robot();
  if (m.walker().segments[1].name != "middle" || m.walker().trunk_joints[0].child != "rear" ||
      m.walker().trunk_joints[1].child != "front")
    throw std::invalid_argument("toRobot: " + m.name + " is not a valid morphology");
  Robot r;
  auto add = [&](const std::string& name, const BodySpec& inertial, int parent,
                 const JointSpec& spec, const Origin& parent_frame, const Origin& child_frame) {
    RobotBody b;
    b.name = name;
    b.inertial = inertial;
    b.parent = parent;
    b.joint.spec = spec;
    b.joint.type = JointType::revolute;
    b.joint.parent_frame = parent_frame;
    b.joint.child_frame = child_frame;
    r.bodies.push_back(std::move(b));
    return static_cast<int>(r.bodies.size()) - 1;
  };
  // The trunk: the middle segment floats, the rear and front hang off it.  A trunk joint's
  // frame sits at parent_point in the middle segment and at child_point in its child.
  add("trunk_middle", m.walker().segments[1].body, -1, JointSpec{}, Origin{}, Origin{});
  std::vector<int> trunk;
  for (const TrunkJoint& tj : m.walker().trunk_joints)
    trunk.push_back(add("trunk_" + tj.child, m.walker().segments[tj.child == "rear" ? 0 : 2].body, 0,
                        tj.joint, Origin{tj.parent_point, {0, 0, 0}},
                        Origin{tj.child_point, {0, 0, 0}}));
  // Legs: the hip yaw frame is the mount frame (turned by mount.yaw about the segment's z);
  // each link frame sits at its proximal joint, the next joint at (length, 0, 0).
  static const char* const kLinks[3] = {"_coxa", "_femur", "_tibia"};
  for (const Leg& leg : m.walker().legs) {
    int parent = leg.segment == "middle" ? 0 : leg.segment == "rear" ? trunk[0] : trunk[1];
    Origin at{leg.mount_position, {0, 0, leg.mount_yaw}};
    for (int j = 0; j < 3; ++j) {
      parent = add(leg.name + kLinks[j], leg.links[j].body, parent, leg.joints[j], at, Origin{});
      r.joint_bodies.push_back(parent);
      at = Origin{{leg.links[j].length, 0, 0}, {0, 0, 0}};
    }
    r.feet.push_back({leg.name, parent, {leg.links[2].length, 0, 0}, m.walker().foot_radius});
  }
  r.joint_bodies.insert(r.joint_bodies.end(), trunk.begin(), trunk.end());
  return r;
}

}  // namespace walker::model
