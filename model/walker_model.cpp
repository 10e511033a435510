#include "model/walker_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace walker::model {
namespace {

SimTK::Vec3 toVec3(const model::Vec3& v) { return SimTK::Vec3(v[0], v[1], v[2]); }

// Mass properties about the body origin from mass, centre of mass and the inertia
// about the centre of mass, all in the body frame.
SimTK::MassProperties massProperties(const BodySpec& b) {
  const SimTK::Vec3 com = toVec3(b.com);
  const SimTK::Inertia I_com(b.inertia.ixx, b.inertia.iyy, b.inertia.izz, b.inertia.ixy,
                             b.inertia.ixz, b.inertia.iyz);
  // shiftFromMassCenter takes the new point measured from the mass center.
  return SimTK::MassProperties(b.mass, com, I_com.shiftFromMassCenter(-com, b.mass));
}

// A Pin rotates about the shared z axis of its F and M frames: align both with `axis`.
SimTK::Rotation axisFrame(const model::Vec3& axis) {
  return SimTK::Rotation(SimTK::UnitVec3(toVec3(axis)), SimTK::ZAxis);
}

// Each surface gets a material whose Simbody combination (Hertz: k^(2/3) in series;
// dissipation and friction weighted / harmonic means of equal values) equals the
// morphology's effective foot-ground parameters.  For two equal stiffnesses s the
// effective one is s / 2^(3/2).
SimTK::ContactMaterial surfaceMaterial(const Contact& c) {
  return SimTK::ContactMaterial(c.stiffness * std::pow(2.0, 1.5), c.dissipation,
                                c.static_friction, c.dynamic_friction, c.viscous_friction);
}

}  // namespace

WalkerModel::WalkerModel(const Morphology& m)
    : morph_(m), matter_(system_), forces_(system_),
      gravity_(forces_, matter_, -SimTK::ZAxis, kGravity) {
  if (auto issues = validateMorphology(m); !issues.empty())
    throw MorphologyError(m.name.empty() ? "<morphology>" : m.name, std::move(issues));

  tracker_ = std::make_unique<SimTK::ContactTrackerSubsystem>(system_);
  contact_ = std::make_unique<SimTK::CompliantContactSubsystem>(system_, *tracker_);
  contact_->setTransitionVelocity(m.contact.transition_velocity);
  contact_->setTrackDissipatedEnergy(true);
  const SimTK::ContactMaterial material = surfaceMaterial(m.contact);

  // Trunk: the middle segment floats; rear and front hang off it on trunk joints.
  const auto& segs = m.segments;
  SimTK::Body::Rigid middle_body(massProperties(segs[1].body));
  base_ = SimTK::MobilizedBody::Free(matter_.Ground(), SimTK::Transform(), middle_body,
                                     SimTK::Transform());
  std::vector<SimTK::MobilizedBody> segment(3);
  segment[1] = base_;
  auto record = [&](const SimTK::MobilizedBody& mb, const BodySpec& b) {
    body_masses_.push_back({mb.getMobilizedBodyIndex(), b.mass, toVec3(b.com)});
  };
  record(base_, segs[1].body);
  std::vector<JointInfo> trunk_info;
  for (const TrunkJoint& tj : m.trunk_joints) {
    const int k = tj.child == "rear" ? 0 : 2;
    SimTK::Body::Rigid body(massProperties(segs[k].body));
    const SimTK::Rotation R = axisFrame(tj.joint.axis);
    SimTK::MobilizedBody::Pin pin(base_, SimTK::Transform(R, toVec3(tj.parent_point)), body,
                                  SimTK::Transform(R, toVec3(tj.child_point)));
    segment[k] = pin;
    record(pin, segs[k].body);
    trunk_info.push_back({tj.joint.name, pin.getMobilizedBodyIndex(), SimTK::UIndex(),
                          SimTK::QIndex(), tj.joint.lower, tj.joint.upper,
                          tj.joint.torque_limit, tj.joint.speed_limit});
  }
  for (const auto& s : segment) segment_bodies_.push_back(s.getMobilizedBodyIndex());

  // Legs: mount frame on its segment, then hip yaw -> coxa, hip pitch -> femur,
  // knee -> tibia.  Link frames keep the mount orientation at q = 0.
  const SimTK::ContactCliqueId feet_clique = SimTK::ContactSurface::createNewContactClique();
  for (const Leg& leg : m.legs) {
    const int seg = leg.segment == "rear" ? 0 : leg.segment == "middle" ? 1 : 2;
    SimTK::MobilizedBody parent = segment[seg];
    SimTK::Transform X_parent_joint(SimTK::Rotation(leg.mount_yaw, SimTK::ZAxis),
                                    toVec3(leg.mount_position));
    for (int j = 0; j < 3; ++j) {
      const JointSpec& js = leg.joints[j];
      const Link& link = leg.links[j];
      SimTK::Body::Rigid body(massProperties(link.body));
      const SimTK::Rotation R = axisFrame(js.axis);
      SimTK::MobilizedBody::Pin pin(
          parent, SimTK::Transform(X_parent_joint.R() * R, X_parent_joint.p()), body,
          SimTK::Transform(R, SimTK::Vec3(0)));
      joints_.push_back({js.name, pin.getMobilizedBodyIndex(), SimTK::UIndex(),
                         SimTK::QIndex(), js.lower, js.upper, js.torque_limit,
                         js.speed_limit});
      record(pin, link.body);
      parent = pin;
      X_parent_joint = SimTK::Transform(SimTK::Vec3(link.length, 0, 0));
    }
    // The foot sphere at the tibia's distal end.
    const SimTK::Vec3 centre(leg.links[2].length, 0, 0);
    SimTK::ContactSurface surface(SimTK::ContactGeometry::Sphere(m.foot_radius), material);
    surface.joinClique(feet_clique);  // feet never collide with each other
    parent.updBody().addContactSurface(SimTK::Transform(centre), surface);
    feet_.push_back({leg.name, parent.getMobilizedBodyIndex(), centre, m.foot_radius});
  }
  joints_.insert(joints_.end(), trunk_info.begin(), trunk_info.end());

  // Ground half-space: its outward normal is -x of its own frame; turn it to +z.
  matter_.Ground().updBody().addContactSurface(
      SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis),
                       SimTK::Vec3(0, 0, m.ground.height)),
      SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), material));

  mass_ = m.totalMass();
}

const SimTK::State& WalkerModel::finalize() {
  if (finalized_) return default_state_;
  default_state_ = system_.realizeTopology();
  nu_ = default_state_.getNU();
  base_u_ = base_.getFirstUIndex(default_state_);
  for (JointInfo& j : joints_) {
    const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(j.body);
    j.u = mb.getFirstUIndex(default_state_);
    j.q = mb.getFirstQIndex(default_state_);
  }
  s_z_ = SimTK::Vector(nu_, 0.0);
  s_z_[base_u_ + 5] = 1.0;  // u_b = [ω; v]: v_z is the sixth
  system_.realizeModel(default_state_);
  finalized_ = true;
  return default_state_;
}

void WalkerModel::setPose(SimTK::State& s, const std::vector<double>& q_joints, double roll,
                          double pitch, double yaw, double clearance,
                          double penetration) const {
  if (static_cast<int>(q_joints.size()) != jointCount())
    throw std::invalid_argument("setPose: " + std::to_string(q_joints.size()) +
                                " joint angles given, the model has " +
                                std::to_string(jointCount()));
  for (int k = 0; k < jointCount(); ++k) s.updQ()[joints_[k].q] = q_joints[k];
  const SimTK::Rotation R(SimTK::BodyRotationSequence, yaw, SimTK::ZAxis, pitch,
                          SimTK::YAxis, roll, SimTK::XAxis);
  base_.setQToFitTransform(s, SimTK::Transform(R, SimTK::Vec3(0)));
  s.updU() = 0;
  system_.realize(s, SimTK::Stage::Position);
  double lowest = std::numeric_limits<double>::infinity();
  for (const FootInfo& f : feet_) {
    const SimTK::Vec3 p = matter_.getMobilizedBody(f.body).findStationLocationInGround(s, f.centre_B);
    lowest = std::min(lowest, p[2] - f.radius);
  }
  base_.setQToFitTransform(
      s, SimTK::Transform(R, SimTK::Vec3(0, 0, morph_.ground.height - lowest + clearance - penetration)));
  system_.realize(s, SimTK::Stage::Position);
}

double WalkerModel::staticPenetration() const {
  // Hertz sphere on a plane: F = 4/3 E* sqrt(r) x^(3/2).
  const double F = mass_ * kGravity / footCount();
  return std::pow(3.0 * F / (4.0 * morph_.contact.stiffness * std::sqrt(morph_.foot_radius)),
                  2.0 / 3.0);
}

SimTK::State WalkerModel::standingState() const {
  if (!finalized_) throw std::logic_error("WalkerModel::standingState() before finalize()");
  SimTK::State s = default_state_;
  setPose(s, morph_.posture, 0, 0, 0, 0, staticPenetration());
  return s;
}

double WalkerModel::gravityPotential(const SimTK::State& s) const {
  return mass_ * kGravity *
         (matter_.calcSystemMassCenterLocationInGround(s)[2] - morph_.ground.height);
}

double WalkerModel::contactPotential(const SimTK::State& s) const {
  double pe = 0;
  for (int i = 0; i < contact_->getNumContactForces(s); ++i)
    pe += contact_->getContactForce(s, i).getPotentialEnergy();
  return pe;
}

double WalkerModel::contactDissipated(const SimTK::State& s) const {
  return contact_->getDissipatedEnergy(s);
}

}  // namespace walker::model
