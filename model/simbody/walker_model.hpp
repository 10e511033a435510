// The Simbody model of a legged robot, built from its model file (a walker Morphology or
// a general robot) through the one general description, model::Robot (model/robot.hpp).
//
// Bodies: the robot's first body (the walker's middle trunk segment) on a Free mobilizer
// from Ground (u_b = [ω; v] in G); every other body on a Pin (revolute and continuous
// joints) or a Slider (prismatic joints) to its parent.  For the walker: the rear and front
// segments on Pin trunk joints, every leg a chain of three Pin joints (hip yaw, hip pitch,
// knee).  Each foot is a sphere that touches the ground plane, and so are the whole-body
// contact spheres of the other bodies, through the ground contact of
// system/ground_contact.hpp: CompliantContactSubsystem's model in closed form (Hertz
// stiffness with Hunt-Crossley dissipation and Stribeck friction; not HuntCrossleyForce,
// which drops contacts: docs/simbody-notes.md), with the dissipated energy tracked in the
// State.
// Gravity is g = 9.81 m/s^2 along -z.
//
// One WalkerModel owns one MultibodySystem.  A System is not thread safe: build one per
// thread (the constructor is cheap and shares nothing global).  Forces (a controller
// host) may be added through forces() before finalize(); after finalize() the topology
// is realized and the index accessors are valid.
#pragma once

#include <Simbody.h>

#include <memory>
#include <string>
#include <vector>

#include <walker/core/constants.hpp>
#include <walker/core/enum_names.hpp>
#include <walker/model/morphology.hpp>
#include <walker/system/legged_system.hpp>

namespace walker::model {

using walker::kGravity;  // core/constants.hpp

/// How the robot meets the world.  `compliant` is the robot itself: a floating base and
/// sphere feet with Hunt-Crossley contact on the ground.  The others are the referee's
/// controls (docs/theory.md section 8), configurations in which some of the paper's
/// assumptions hold exactly:
///  - fixed_base: the base's Free mobilizer locked where the State puts it (u_b = 0, no
///    motion of the base at all) and no ground: the legs move in the air;
///  - rotation_locked: the floating base kept at the identity orientation by a Simbody
///    ConstantOrientation constraint (ω_b = 0, so the base-rotation residual P_rot is 0),
///    compliant feet as usual;
///  - rigid_feet: every foot held by a Simbody Constraint::Ball that fixes its sphere's
///    centre where the State given to applyMechanics has it (the feet touching the ground
///    in the standing State), and no ground half-space (no compliant contact force
///    anywhere): an ideal constraint at a fixed point, whose reaction does no work
///    (docs/theory.md section 8.2).  Every foot is a stance foot.
enum class Mechanics { compliant, fixed_base, rotation_locked, rigid_feet };
constexpr EnumNames<Mechanics, 4> enumNames(Mechanics) {
  return {"mechanics",
          {{{Mechanics::compliant, "compliant"},
            {Mechanics::fixed_base, "fixed-base"},
            {Mechanics::rotation_locked, "rotation-locked"},
            {Mechanics::rigid_feet, "rigid-feet"}}}};
}
inline const char* toString(Mechanics m) { return enumToString(m); }

class WalkerModel {
 public:
  /// Builds the System.  Throws MorphologyError if `m` is invalid.
  explicit WalkerModel(const Morphology& m, Mechanics mechanics = Mechanics::compliant);
  WalkerModel(const WalkerModel&) = delete;
  WalkerModel& operator=(const WalkerModel&) = delete;

  const Morphology& morphology() const { return morph_; }
  Mechanics mechanics() const { return mechanics_; }
  /// The general description the System was built from (toRobot of the morphology).
  const Robot& robot() const { return robot_; }

  SimTK::MultibodySystem& system() { return system_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  SimTK::GeneralForceSubsystem& forces() { return forces_; }
  /// The robot's contact with the ground (null under fixed_base and rigid_feet).
  const host::GroundContact* groundContact() const { return ground_contact_; }
  const SimTK::MobilizedBody::Free& base() const { return base_; }

  /// This System as the host reads it (system/legged_system.hpp): the base, the joints
  /// with their limits, the feet, the contact subsystem, the bodies' masses, the posture,
  /// gravity and the ground's height.  A host is added with it before finalize().
  host::LeggedSystem legged();

  /// Realizes the topology (once) and resolves indices; returns the default State.
  const SimTK::State& finalize();
  bool finalized() const { return finalized_; }

  int jointCount() const { return static_cast<int>(joints_.size()); }
  /// The actuated joints in the robot's joint numbering (the walker's: the paper's), their
  /// u and q valid after finalize().
  const std::vector<host::ActuatedJoint>& joints() const { return joints_; }
  const std::vector<host::Foot>& feet() const { return feet_; }
  int footCount() const { return static_cast<int>(feet_.size()); }
  double totalMass() const { return mass_; }
  /// The moving bodies with their mass and mass-centre station (body frame), from the
  /// description: no State needed, so controllers need not query Simbody per call.
  const std::vector<host::BodyMass>& bodyMasses() const { return body_masses_; }
  /// Index of the base's first u (ω_x); u_b occupies [baseU, baseU + 6).
  int baseU() const { return base_u_; }
  /// s_z: the generalized speed that translates the whole robot up at 1 m/s (size nu).
  const SimTK::Vector& s_z() const { return s_z_; }
  int nu() const { return nu_; }
  /// The standing posture, joint numbering.
  const std::vector<double>& posture() const { return morph_.posture; }

  /// Sets joint values (joint numbering) and zero speeds, places the base with the given
  /// roll/pitch/yaw (R = Rz Ry Rx) at horizontal position (x, y), and lifts it so that
  /// the lowest foot sphere touches the ground (minus `penetration`, plus `clearance`).
  /// Under Mechanics::rotation_locked the base must be level with zero yaw (the
  /// constraint's orientation): other angles throw std::invalid_argument.  Under
  /// fixed_base the base is placed the same way (the feet where the ground would be).
  void setPose(SimTK::State& s, const std::vector<double>& q_joints, double roll = 0,
               double pitch = 0, double yaw = 0, double clearance = 0,
               double penetration = 0) const;
  /// The standing State: posture, level trunk, feet pressed into the ground by the
  /// static Hertz penetration of m g shared equally by the feet (rigid feet: touching).
  SimTK::State standingState() const;
  /// Puts the mechanics into a State whose pose and speeds are set: under fixed_base the
  /// base's mobilizer is locked at its pose (its speeds become zero); under rigid_feet each
  /// foot's Ball is put where the foot's sphere centre is and the speeds are projected
  /// onto the constraints (System::projectU: the nearest u, in the mass-weighted norm, with
  /// every centre at rest).  Call last, after the pose; harmless for the other mechanics.
  void applyMechanics(SimTK::State& s) const;
  /// Height of each foot sphere's lowest point over the ground plane at `s` (realized to
  /// Position) [m], in foot order: negative when pressed in.
  std::vector<double> footClearances(const SimTK::State& s) const;
  /// Static penetration of one foot carrying m g / (number of feet) [m] (with the feet's
  /// mean radius when they differ).
  double staticPenetration() const;

  // Read-outs used by controllers, checks and output.
  double jointAngle(const SimTK::State& s, int k) const { return s.getQ()[joints_[k].q]; }
  double jointRate(const SimTK::State& s, int k) const { return s.getU()[joints_[k].u]; }
  /// Gravity potential m g z_c (zero at the ground plane's height) [J].
  double gravityPotential(const SimTK::State& s) const;

 private:
  void build();
  /// z of each foot sphere's lowest point in Ground.
  std::vector<double> footBottoms(const SimTK::State& s) const;

  Morphology morph_;
  Mechanics mechanics_;
  Robot robot_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Gravity gravity_;
  std::unique_ptr<SimTK::ContactTrackerSubsystem> tracker_;
  std::unique_ptr<SimTK::CompliantContactSubsystem> contact_;
  host::GroundContact* ground_contact_ = nullptr;  ///< owned by its Force; none without ground
  SimTK::MobilizedBody::Free base_;
  std::vector<host::ActuatedJoint> joints_;
  std::vector<host::Foot> feet_;
  std::vector<SimTK::Constraint::Ball> foot_balls_;  ///< rigid_feet: one per foot
  std::vector<host::BodyMass> body_masses_;
  double mass_ = 0;
  int base_u_ = -1;
  int nu_ = 0;
  SimTK::Vector s_z_;
  bool finalized_ = false;
  SimTK::State default_state_;
};

}  // namespace walker::model
