// What the host (host.hpp) needs to know about a Simbody legged system it did not build:
// the floating base, the actuated mobilizers in order with their limits, the feet, the
// contact subsystem, the bodies' masses, the standing posture, and the subsystems the host
// adds itself to.  Plain references and indices: build the System as you like, describe it,
// add the host, then realize the topology.  The host resolves the mobilizers' q and u
// indices itself when the topology and model are realized; it reads no index of the
// description that needs a realized State.
//
// These records are the one description of joints, feet and bodies: a System built from a
// model file (model::WalkerModel, model/simbody/walker_model.hpp) keeps its own in them
// and hands them to the host through WalkerModel::legged().
//
// Conventions the laws rely on (docs/theory.md section 2):
//  - the base is a MobilizedBody::Free on Ground, u_b = [ω; v] in Ground;
//  - gravity of magnitude `gravity` acts along -z of Ground;
//  - each foot is a sphere on its body that touches the ground through the
//    CompliantContactSubsystem, or through the System's own GroundContact
//    (system/ground_contact.hpp, the walker's); any other moving contact (whole-body
//    contact, on a body that carries no foot) is outside the measurement and the law, and
//    the host books the ground's work on it as W_body;
//  - every other moving body is in `bodies` (the host's centre of mass is theirs).
// The references must outlive the host and every State in use.
#pragma once

#include <Simbody.h>

#include <optional>
#include <string>
#include <vector>

#include <walker/core/constants.hpp>
#include <walker/system/ground_contact.hpp>

namespace walker::host {

/// An actuated mobilizer with one q and one u (a Pin, a Slider, ...).
struct ActuatedJoint {
  std::string name;
  SimTK::MobilizedBodyIndex body;  ///< the mobilizer's body
  double lower = -SimTK::Infinity, upper = SimTK::Infinity;  ///< angle (position) limits
  double torque_limit = SimTK::Infinity;  ///< [N m] (N for a slider)
  double speed_limit = SimTK::Infinity;   ///< [rad/s] ([m/s]): the torque-speed line's end
  /// The mechanical stops at the limits (the host's, when HostOptions::joint_stops): k
  /// [N m/rad], unset for core/constants.hpp's default (walker::stopStiffness), and d [s/rad].
  std::optional<double> stop_stiffness;
  double stop_dissipation = kStopDissipation;
  /// The mobilizer's generalized speed and coordinate once the topology is realized, for
  /// the builder's own read-outs (WalkerModel::finalize fills them); the host does not read
  /// them (it resolves its own at realizeModel).
  SimTK::UIndex u{};
  SimTK::QIndex q{};
};

/// A sphere foot: its body, the sphere's centre on it and its radius.
struct Foot {
  std::string name;                ///< the foot's name: the walker's leg, a robot's foot
  SimTK::MobilizedBodyIndex body;
  SimTK::Vec3 centre_B;            ///< in the body frame [m]
  double radius = 0;               ///< [m]
};

/// A moving body's mass and mass-centre station (body frame).
struct BodyMass {
  SimTK::MobilizedBodyIndex body;
  double mass = 0;                 ///< [kg]
  SimTK::Vec3 com_B;               ///< [m]
};

struct LeggedSystem {
  /// The references and the base; fill the rest field by field.
  LeggedSystem(SimTK::MultibodySystem& system, SimTK::GeneralForceSubsystem& forces,
               const SimTK::CompliantContactSubsystem& contact,
               const SimTK::ContactTrackerSubsystem& tracker, SimTK::MobilizedBodyIndex base)
      : system(system), forces(forces), contact(contact), tracker(tracker), base(base) {}

  SimTK::MultibodySystem& system;            ///< the host adds its event handler here
  SimTK::GeneralForceSubsystem& forces;      ///< and its Force here
  const SimTK::CompliantContactSubsystem& contact;
  const SimTK::ContactTrackerSubsystem& tracker;
  SimTK::MobilizedBodyIndex base;            ///< a MobilizedBody::Free on Ground
  std::vector<ActuatedJoint> joints;         ///< the law's joint order
  std::vector<Foot> feet;
  /// Rigid feet (docs/theory.md section 8.2): one Constraint::Ball per foot, in foot order,
  /// Ground its body 1 and the foot's body its body 2, holding the foot's point on the
  /// ground.  Then the contact forces are these constraints' reactions (at their point on
  /// the foot), every foot is in contact, and the contact subsystem is not read.  Empty:
  /// compliant feet through `contact`.
  std::vector<SimTK::ConstraintIndex> foot_constraints;
  /// The System's own sphere-ground contact (the walker's: system/ground_contact.hpp), read
  /// beside `contact`; null: the contact subsystem's only.
  const GroundContact* ground_contact = nullptr;
  std::vector<BodyMass> bodies;              ///< every moving body once (movingBodies())
  std::vector<double> posture;               ///< the set point q_d when no reference is given
  double gravity = kGravity;                 ///< [m/s^2], along -z
  double ground_height = 0;                  ///< z of the ground plane: the zero of m g z_c [m]

  const SimTK::SimbodyMatterSubsystem& matter() const { return system.getMatterSubsystem(); }
  int jointCount() const { return static_cast<int>(joints.size()); }
  int footCount() const { return static_cast<int>(feet.size()); }
  double totalMass() const;
};

/// One contact of the robot with the ground: the robot's body, the contact point and the
/// ground's force on the body there ([moment about the point; force]), in Ground.
struct GroundTouch {
  SimTK::MobilizedBodyIndex body;
  SimTK::Vec3 point;
  SimTK::SpatialVec force;
};

/// Calls f(const GroundTouch&) for every contact of the robot with the ground in `s`
/// (realized to Velocity), from both sources: the System's GroundContact and its
/// CompliantContactSubsystem.  Rigid feet (foot_constraints) have no contact force: none.
template <class F>
void forEachGroundContact(const LeggedSystem& sys, const SimTK::State& s, F&& f) {
  if (!sys.foot_constraints.empty()) return;
  if (sys.ground_contact)
    for (const SphereContact& c : sys.ground_contact->contacts(s))
      f(GroundTouch{c.body, c.point, SimTK::SpatialVec(SimTK::Vec3(0), c.force)});
  const int nc = sys.contact.getNumContactForces(s);
  for (int k = 0; k < nc; ++k) {
    const SimTK::ContactForce& cf = sys.contact.getContactForce(s, k);
    const SimTK::Contact& ct = sys.tracker.getActiveContacts(s).getContactById(cf.getContactId());
    const SimTK::MobilizedBodyIndex b2 =
        sys.tracker.getMobilizedBody(ct.getSurface2()).getMobilizedBodyIndex();
    // The force is reported on surface 2; the ground half-space is normally surface 1.
    GroundTouch t{b2, cf.getContactPoint(), cf.getForceOnSurface2()};
    if (b2 == SimTK::GroundIndex) {
      t.body = sys.tracker.getMobilizedBody(ct.getSurface1()).getMobilizedBodyIndex();
      t.force = -t.force;
    }
    f(t);
  }
}

/// The contacts' potential energy, both sources [J].
double contactPotentialEnergy(const LeggedSystem& sys, const SimTK::State& s);
/// The energy the contacts have dissipated, both sources [J]; NaN when neither tracks it.
double contactDissipatedEnergy(const LeggedSystem& sys, const SimTK::State& s);

/// Every moving body of `matter` with its default mass properties (call before or after
/// realizing the topology; the masses are the bodies' defaults).
std::vector<BodyMass> movingBodies(const SimTK::SimbodyMatterSubsystem& matter);

/// Checks a description against its System; throws std::invalid_argument naming the field
/// and the value: no joints or feet, a posture of another size, a body index out of range,
/// a base that is not a Free mobilizer on Ground, a joint on the base or twice, a foot
/// radius <= 0, limits that are not positive, a body missing from `bodies` or a negative
/// mass, gravity <= 0.
void validate(const LeggedSystem& s);

}  // namespace walker::host
