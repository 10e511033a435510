// A general floating-base legged robot, as data: the one description the Simbody builder
// (model/simbody/walker_model.hpp) builds from.  A tree of rigid bodies, each but the first on a
// one-degree-of-freedom joint (revolute, continuous or prismatic) to its parent; the first
// body floats; sphere feet on some bodies.  The walker's morphology is compiled into this
// description (toRobot in model/morphology.hpp), and an imported URDF robot is stored as one
// (model/urdf_import.hpp).  No Simbody here.
//
// Frames and conventions:
//  - Each joint has a joint frame J.  `parent_frame` places J in the parent body's frame and
//    `child_frame` places it in the child body's frame at q = 0 (URDF: the child frame is
//    the joint frame, child_frame = identity).  So, at joint value q, the child body frame
//    in the parent frame is X_PC = parent_frame * Motion(q) * child_frame^-1.
//  - `axis` is a unit vector in J.  Revolute and continuous joints rotate the child about
//    it by q [rad] (right-hand rule); prismatic joints translate it along it by q [m].
//  - An Origin is a translation and a roll-pitch-yaw rotation as URDF writes them:
//    R = Rz(yaw) Ry(pitch) Rx(roll), x_parent = R x_child + xyz.
//  - A continuous joint has no position limits: lower = -inf, upper = +inf.
//  - Joint numbering: `joint_bodies` lists, for joint k, the body it moves.  The walker's is
//    the paper's (legs, then the trunk joints); an imported robot's is the URDF's joint
//    order, depth-first from the root.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <walker/core/constants.hpp>
#include <walker/core/enum_names.hpp>

namespace walker::model {

using Vec3 = std::array<double, 3>;
inline Eigen::Vector3d toEigen(const Vec3& v) { return {v[0], v[1], v[2]}; }
inline Vec3 toVec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Inertia about the body's centre of mass, in the body frame [kg m^2].  ixy, ixz, iyz are
/// the off-diagonal elements of the inertia matrix (the negated products of inertia), as in
/// URDF and Simbody.
struct Inertia {
  double ixx = 0, iyy = 0, izz = 0, ixy = 0, ixz = 0, iyz = 0;
};

/// A joint's name, axis, limits, actuator limits and stops.
struct JointSpec {
  std::string name;          ///< unique over the whole robot
  Vec3 axis{0, 0, 1};        ///< unit axis (in a Robot: in the joint frame J)
  double lower = 0;          ///< lower position limit [rad] or [m]
  double upper = 0;          ///< upper position limit [rad] or [m]
  double torque_limit = 0;   ///< actuator stall torque [N m] (prismatic: force [N]), > 0
  double speed_limit = 0;    ///< actuator no-load speed [rad/s] (prismatic: [m/s]), > 0
  /// The mechanical stop at each limit, a Hunt-Crossley stop: beyond the limit by x and
  /// moving further in at ẋ, the torque k x (1 + d ẋ) pushes back, never pulling.  A model
  /// file's optional "stop": {"stiffness": k, "dissipation": d}; absent, the defaults of
  /// core/constants.hpp: k = kStopStiffnessPerTorque × torque_limit (the actuator's whole
  /// torque presses 0.01 rad into the stop), d = kStopDissipation.
  std::optional<double> stop_stiffness;  ///< k [N m/rad] (prismatic: [N/m]), > 0
  double stop_dissipation = kStopDissipation;  ///< d [s/rad] (prismatic: [s/m]), >= 0
};

/// A rigid body's mass properties.
struct BodySpec {
  double mass = 0;           ///< [kg], > 0
  Vec3 com{0, 0, 0};         ///< centre of mass in the body frame [m]
  Inertia inertia;           ///< about the centre of mass [kg m^2]
};

/// Foot-ground contact: Hertz stiffness with Hunt-Crossley dissipation and Stribeck
/// friction, as Simbody's CompliantContactSubsystem models it.  These are the
/// effective parameters of the foot/ground pair (the builder gives both surfaces
/// materials whose combination equals them).
struct Contact {
  double stiffness = 0;            ///< effective Hertz modulus E* [Pa], > 0
  double dissipation = 0;          ///< Hunt-Crossley c [s/m], >= 0
  double static_friction = 0;      ///< >= dynamic_friction >= 0
  double dynamic_friction = 0;
  double viscous_friction = 0;     ///< [s/m], >= 0
  double transition_velocity = 0;  ///< Stribeck transition velocity [m/s], > 0
};

struct Ground {
  double height = 0;               ///< z of the ground plane [m]
};

enum class JointType { revolute, continuous, prismatic };
constexpr EnumNames<JointType, 3> enumNames(JointType) {
  return {"joint type",
          {{{JointType::revolute, "revolute"},
            {JointType::continuous, "continuous"},
            {JointType::prismatic, "prismatic"}}}};
}
inline const char* toString(JointType t) { return enumToString(t); }
/// "revolute", "continuous", "prismatic"; std::invalid_argument otherwise.
inline JointType parseJointType(const std::string& s) { return enumParse<JointType>(s); }

/// A rigid transform: x_parent = R(rpy) x_child + xyz, R = Rz(yaw) Ry(pitch) Rx(roll).
struct Origin {
  Vec3 xyz{0, 0, 0};         ///< [m]
  Vec3 rpy{0, 0, 0};         ///< roll, pitch, yaw [rad]
};

/// The joint that carries a body on its parent.
struct RobotJoint {
  JointSpec spec;            ///< name, axis (in J), limits, actuator limits
  JointType type = JointType::revolute;
  Origin parent_frame;       ///< J in the parent body frame
  Origin child_frame;        ///< J in the child body frame (URDF: identity)
};

/// A body's drawn shape: a URDF <collision> (or <visual>) box, cylinder or sphere, for the
/// animation and the URDF export; the dynamics do not see it.
enum class ShapeKind { box, cylinder, sphere };
constexpr EnumNames<ShapeKind, 3> enumNames(ShapeKind) {
  return {"shape kind",
          {{{ShapeKind::box, "box"}, {ShapeKind::cylinder, "cylinder"}, {ShapeKind::sphere, "sphere"}}}};
}
inline const char* toString(ShapeKind k) { return enumToString(k); }
struct BodyShape {
  ShapeKind kind = ShapeKind::box;
  Vec3 size{0, 0, 0};        ///< box: its sides [m]
  double radius = 0;         ///< cylinder and sphere [m]
  double length = 0;         ///< cylinder, along the shape frame's z [m]
  Origin origin;             ///< the shape frame in the body frame
};

struct RobotBody {
  std::string name;
  BodySpec inertial;         ///< mass, centre of mass, inertia about it (body frame)
  int parent = -1;           ///< index into Robot::bodies; -1 for the floating base only
  RobotJoint joint;          ///< to the parent; unused for the floating base
  std::vector<BodyShape> shapes;  ///< drawn shapes; none: drawn as the box of its inertia
};

/// A sphere foot.
struct RobotFoot {
  std::string name;          ///< for output (CSV columns F_<name>_x, ...): a leg or link name
  int body = 0;              ///< index into Robot::bodies
  Vec3 centre{0, 0, 0};      ///< sphere centre in the body frame [m]
  double radius = 0;         ///< [m], > 0
};

struct Robot {
  /// bodies[0] floats; every other body comes after its parent.
  std::vector<RobotBody> bodies;
  /// The joint numbering: joint k moves bodies[joint_bodies[k]] (each body but the first
  /// exactly once).
  std::vector<int> joint_bodies;
  std::vector<RobotFoot> feet;

  int jointCount() const { return static_cast<int>(joint_bodies.size()); }
  const RobotJoint& joint(int k) const { return bodies.at(joint_bodies.at(k)).joint; }
  std::vector<std::string> jointNames() const;
  /// Index of a joint by name, or -1.
  int jointIndex(const std::string& name) const;
  /// Index of a body by name, or -1.
  int bodyIndex(const std::string& name) const;
  double totalMass() const;
};

/// The rotation R = Rz(yaw) Ry(pitch) Rx(roll) and the transform of an Origin.
Eigen::Matrix3d rotation(const Vec3& rpy);
Eigen::Isometry3d transform(const Origin& o);
/// The roll-pitch-yaw angles of a rotation matrix (pitch in [-π/2, π/2]).
Vec3 rpyOf(const Eigen::Matrix3d& R);

/// The motion of a joint at value q, in its joint frame: a rotation about, or a
/// translation along, its axis.
Eigen::Isometry3d jointMotion(const RobotJoint& j, double q);

/// The box of uniform density with a body's mass and inertia about its centre of mass,
/// along the inertia's principal axes: side a_i = sqrt(6 (I_j + I_k - I_i) / m), at least
/// 0.1 mm (a rod's inertia has a zero side).  `valid` is false for a body without mass or
/// with an inertia that has no eigen-decomposition.
// (Plain matrices, not an Eigen::Isometry3d: a Transform member instantiates Eigen code
// that, in a user's file with `using namespace SimTK`, picks Simbody's generic operator!=;
// the installed-package consumer test caught it.)
struct InertiaBox {
  bool valid = false;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< its sides [m]
  /// The box frame in the body frame: x_body = rotation x_box + centre.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
};
InertiaBox inertiaBox(const BodySpec& b);

/// A sphere that touches the ground (model/walker_model.cpp turns it into a Hertz contact
/// surface with the feet's material, like a foot, but outside the measurement and the law).
struct ContactSphere {
  int body = 0;              ///< index into Robot::bodies
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< in the body frame [m]
  double radius = 0;         ///< [m]
};
/// The ground contact of every body that carries no foot (a foot's body touches through its
/// sphere alone), as spheres: a sphere shape as itself; a box as the spheres of radius r =
/// its smallest half-side in its corners, inset by r so that they touch its faces (corners
/// that coincide counted once: a rod's box is two spheres); a cylinder as its bounding box;
/// a body without shapes as the box of its inertia (none for a body without mass).
/// Spheres, not bricks: Simbody's brick-half-space penalty contact resting flat chattered
/// (CPodes at 1e-6 took 50 000 steps for 1.5 s of a trunk at rest and drifted 4x its energy
/// tolerance), while a Hertz sphere is the feet's own well-behaved contact.  Whole-body
/// contact: a robot that falls lands on its trunk and thighs instead of passing through
/// the floor.
std::vector<ContactSphere> groundContactSpheres(const Robot& r);

/// The joints between the floating base and foot `foot` (joint numbers, the base's first).
std::vector<int> footChain(const Robot& r, int foot);

/// Forward kinematics: every body's frame in the floating base's frame, for joint values q
/// (joint numbering, size jointCount(); std::invalid_argument otherwise).
std::vector<Eigen::Isometry3d> bodyPoses(const Robot& r, const std::vector<double>& q);

}  // namespace walker::model
