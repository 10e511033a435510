// Morphology of a reconfigurable legged walker, as data.
//
// A morphology describes a three-segment trunk (rear, middle, front joined by two
// trunk joints), any number (>= 2) of three-joint legs (hip yaw, hip pitch, knee),
// sphere feet, a standing posture, the foot-ground contact material and the ground.
// It is loaded from JSON (schema_version 1), validated completely (every problem is
// reported with its JSON path, the value found and what was expected), and turned
// into a Simbody System by model/simbody/walker_model.hpp.  This header has no Simbody
// dependency.
//
// A model file may instead hold a general robot ("kind": "robot"; the layout is in
// model/robot_file.cpp), such as one that model/urdf_import.hpp imports from URDF:
// Morphology::body then holds a Robot (its bodies, joints and feet, model/robot.hpp) instead
// of the walker's body, and the name, description, posture, contact and ground are the same
// fields as the walker's.
//
// Frames and conventions (docs/theory.md section 1):
//  - Every body frame has x forward, y left, z up when the walker stands with all
//    joint angles zero and the trunk level.  Quantities are in SI units.
//  - The middle trunk segment is the floating base.  The rear and front segments hang
//    off it through the trunk joints: a trunk joint is located at `parent_point` in the
//    middle segment frame and at `child_point` in the child segment frame; at q = 0 the
//    child frame has the middle frame's orientation.
//  - A leg is mounted on a trunk segment at `mount.position`, its mount frame rotated
//    by `mount.yaw` about the segment's z axis.  At zero joint angles the leg's links
//    all lie along the mount frame's +x axis (outward).  Link frames have their origin
//    at the link's proximal joint and the mount frame's orientation at q = 0; the
//    coxa ends at the hip-pitch joint, the femur at the knee and the tibia at the foot
//    sphere's centre.
//  - Joint axes are unit vectors (normalised on load) in the parent link frame; a
//    positive angle rotates the child about the axis by the right-hand rule.  With
//    the default pitch axis +y, a positive hip pitch or knee angle moves the distal
//    link downward.
//  - Joint numbering (the paper's): legs in file order, three joints each (hip yaw,
//    hip pitch, knee), then the two trunk joints (rear, front).  Leg joint names are
//    `<leg>_hip_yaw`, `<leg>_hip_pitch`, `<leg>_knee`.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <walker/core/json_issue.hpp>
#include <walker/model/robot.hpp>

namespace walker::model {

struct TrunkSegment {
  std::string name;          ///< "rear", "middle" or "front"
  Vec3 size{0, 0, 0};        ///< box extents along x, y, z [m], > 0
  BodySpec body;
};

struct TrunkJoint {
  JointSpec joint;
  std::string child;         ///< "rear" or "front"
  Vec3 parent_point{0, 0, 0};///< joint location in the middle segment frame [m]
  Vec3 child_point{0, 0, 0}; ///< joint location in the child segment frame [m]
};

struct Link {
  double length = 0;         ///< proximal joint to distal joint (or foot centre) [m], > 0
  double radius = 0;         ///< display / URDF cylinder radius [m], > 0
  BodySpec body;
};

struct Leg {
  std::string name;          ///< e.g. "RR"; joint names are derived from it
  std::string segment;       ///< trunk segment it is mounted on
  Vec3 mount_position{0, 0, 0};  ///< in the segment frame [m]
  double mount_yaw = 0;      ///< rotation of the mount frame about segment z [rad]
  std::array<JointSpec, 3> joints;  ///< hip_yaw, hip_pitch, knee
  std::array<Link, 3> links;        ///< coxa, femur, tibia
};

/// The walker's own body: a three-segment trunk and its legs with sphere feet.
struct WalkerBody {
  std::array<TrunkSegment, 3> segments;   ///< rear, middle, front (in that order)
  std::array<TrunkJoint, 2> trunk_joints; ///< rear (joint n-1), front (joint n)
  std::vector<Leg> legs;                  ///< paper order: RR, FR, FL, RL for four legs
  double foot_radius = 0;                 ///< [m], > 0
};

/// A model file: the walker's morphology, or (kind "robot") a general robot such as one
/// imported from URDF.  Every command and library call that takes a morphology takes
/// either; the Simbody builder builds both from their Robot description (toRobot).
struct Morphology {
  int schema_version = 1;
  std::string name;
  std::string description;
  /// What the file describes: the walker's body (the default), or a general robot
  /// (model/robot.hpp): its body tree, joints and feet.
  std::variant<WalkerBody, Robot> body;
  // Both:
  std::vector<double> posture;            ///< standing joint values, joint numbering [rad, m]
  Contact contact;
  Ground ground;

  bool isRobot() const { return std::holds_alternative<Robot>(body); }
  /// The walker's body or the robot; std::bad_variant_access for the other kind.
  WalkerBody& walker() { return std::get<WalkerBody>(body); }
  const WalkerBody& walker() const { return std::get<WalkerBody>(body); }
  Robot& robot() { return std::get<Robot>(body); }
  const Robot& robot() const { return std::get<Robot>(body); }
  /// Number of actuated joints: the walker's 3 per leg plus the two trunk joints.
  int jointCount() const;
  /// Number of feet: the walker's legs, a robot's feet.
  int footCount() const;
  /// The joint specifications in joint numbering (the walker's: paper order).
  std::vector<const JointSpec*> joints() const;
  /// Joint names in joint numbering.
  std::vector<std::string> jointNames() const;
  /// Sum of every body's mass [kg].
  double totalMass() const;
  /// Index of a joint by name, or -1.
  int jointIndex(const std::string& name) const;
};

/// The ranges a morphology must lie in, beyond signs and finiteness: generous bounds for
/// a legged robot from a few grams to a few tonnes, so that a typo (1e308 kg) is refused
/// before it reaches the simulator as an infinite total mass or NaN torques.
namespace limits {
constexpr int kMaxLegs = 64;
constexpr double kMaxBodyMass = 1e3;      ///< one segment or link [kg]
constexpr double kMaxTotalMass = 1e4;     ///< every body together [kg]
constexpr double kMaxLength = 10;         ///< sizes, lengths, radii, |coordinates| [m]
constexpr double kMaxGroundHeight = 1e3;  ///< |ground height| [m]
constexpr double kMaxAngle = 6.283185307179586;  ///< |joint limits|, |mount yaw|: 2π [rad]
/// |revolute joint limits| of a robot file or an imported URDF: 4π [rad].  A multi-turn
/// drive's joint may turn more than once either way (ANYbotics' ANYmal URDFs give ±3π).
constexpr double kMaxRevoluteLimit = 12.566370614359172;
constexpr double kMaxTorque = 1e5;        ///< actuator torque limit [N m]
constexpr double kMaxSpeed = 1e4;         ///< actuator speed limit [rad/s]
constexpr double kMaxStopStiffness = 1e9; ///< a joint stop's stiffness [N m/rad]
constexpr double kMaxStiffness = 1e13;    ///< effective Hertz modulus [Pa] (diamond: 1e12)
constexpr double kMaxDamping = 1e4;       ///< dissipation and viscous friction [s/m]
constexpr double kMaxFriction = 10;       ///< friction coefficients
constexpr double kMaxTransitionVelocity = 100;  ///< [m/s]
/// The largest model [joints]: a robot file's, an imported URDF's (its <joint> elements), a
/// walker's (3 per leg + 2: 64 legs make 194).  Every loader refuses more before it walks
/// the model.
constexpr int kMaxJoints = 256;
/// The most bodies (the floating base and one per joint; a URDF's <link> elements).
constexpr int kMaxBodies = kMaxJoints + 1;
/// The static Hertz penetration of a foot carrying the whole weight m g alone, as a
/// fraction of its radius, must stay below this: d = (3 m g / (4 E* sqrt(R)))^(2/3) <
/// 0.5 R.  Hertz's law is a small-penetration law; a foot sunk deeper than half its radius
/// (a tiny radius, a soft ground) is outside it, and the simulation diverges.
constexpr double kMaxFootPenetration = 0.5;
}  // namespace limits
// An inertia's components are bounded by mass × kMaxLength² (a radius of gyration of at
// most kMaxLength).  Names (of the morphology, legs and trunk joints) are safe names:
// 1 to 64 characters from A-Z a-z 0-9 _ . - starting with a letter or a digit, because
// they become CSV column names, file names and plot labels.

/// The general description the Simbody builder builds from: a robot's own, or the walker's
/// compiled into one (bodies trunk_middle (the floating base), trunk_rear, trunk_front,
/// then <leg>_coxa, _femur, _tibia per leg; joints in paper order; the feet named by their
/// legs, sphere centres at the tibias' ends).  `m` must be valid.
Robot toRobot(const Morphology& m);

/// One problem found while loading a JSON file (core/json_issue.hpp).
using walker::JsonIssue;
using MorphologyIssue = JsonIssue;

/// Thrown when a morphology is invalid; carries every problem found.
class MorphologyError : public std::runtime_error {
 public:
  MorphologyError(std::string source, std::vector<MorphologyIssue> issues);
  const std::vector<MorphologyIssue>& issues() const { return issues_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<MorphologyIssue> issues_;
};

/// Parse and validate morphology JSON text.  `source` names it in messages.
/// Throws MorphologyError listing every problem (JSON syntax errors included).
Morphology parseMorphology(const std::string& json_text, const std::string& source = "<text>");

/// Load a morphology from a file path.  Throws MorphologyError (unreadable file too).
Morphology loadMorphologyFile(const std::string& path);

/// Check a Morphology built in code with the same rules as the loader; returns the
/// problems (empty when valid).
std::vector<MorphologyIssue> validateMorphology(const Morphology& m);

/// Serialise to JSON text (schema_version 1, pretty-printed).  parseMorphology of the
/// result gives back an identical Morphology.
std::string toJson(const Morphology& m);

/// Names of the compiled-in presets ("mammal", "arachnid").
std::vector<std::string> presetNames();
/// A compiled-in preset; throws std::invalid_argument for an unknown name, naming it
/// and the known presets.
Morphology preset(const std::string& name);
/// The preset's JSON text as shipped in model/presets/<name>.json.
std::string presetJson(const std::string& name);
/// A preset name or a file path: presets first, then files.
Morphology loadMorphology(const std::string& preset_or_path);

/// A morphology like `base` with `legs` legs, for benchmarks and scaling studies (the
/// growth of the controller's cost with n = 3 legs + 2).  `legs` must be an even number
/// in [2, limits::kMaxLegs] (std::invalid_argument naming the value otherwise); `base`
/// must be valid
/// (MorphologyError otherwise) and have at least one right leg (mount at y < 0 in the
/// middle segment frame) and one left leg (y > 0).
///
/// The legs come in legs/2 pairs, one right and one left leg at the same station along
/// the trunk.  The stations are spread evenly, in the middle segment frame at q = 0,
/// from the base's rear-most to its front-most leg mount (from the rear to the front
/// segment's origin if the base's mounts share one x), and each is mounted on the trunk
/// segment whose box contains it (the nearest one when it falls into a gap).  Each right
/// leg copies the base's first right leg (joints, links, mount yaw, mount y and z); each
/// left leg the base's first left leg.  A leg's standing angles are interpolated linearly
/// in x between the base's legs of the same side (so the arachnid's fore/aft splay turns
/// from rearward to forward along the trunk), clamped to the joint limits; the trunk
/// joints and their posture are the base's.
///
/// Order (the paper's convention generalised: once round the body, counter-clockwise seen
/// from above, starting at the rear right): the right legs from rear to front, then the
/// left legs from front to rear.  Names: 1 pair "MR", "ML"; 2 pairs "RR", "FR", "FL",
/// "RL" (so withLegCount(preset, 4) has the preset's legs, order and posture); 3 pairs
/// "RR", "MR", "FR", "FL", "ML", "RL"; k > 3 pairs "P1R" (rear) .. "PkR", "PkL" .. "P1L".
///
/// Nothing is rescaled: the total mass grows with the legs (trunk plus legs x one leg's
/// mass), and so does the load the trunk joints carry.  The feet stay the base's, so with
/// enough legs the whole weight on one foot presses it in deeper than the penetration rule
/// allows (limits::kMaxFootPenetration; the presets: beyond 22 legs), and the result is
/// refused with a MorphologyError naming /foot/radius.  Legs of close stations may overlap
/// in space; feet never collide with each other in the model, so that is harmless.
Morphology withLegCount(const Morphology& base, int legs);

}  // namespace walker::model
