#include <walker/model/simbody/walker_model.hpp>

#include <algorithm>
#include <cmath>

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

// A Pin rotates about, a Slider translates along, one axis of its F and M frames (z and x):
// the frame whose `mobilizer_axis` is `axis`.
SimTK::Rotation axisFrame(const model::Vec3& axis, SimTK::CoordinateAxis mobilizer_axis) {
  return SimTK::Rotation(SimTK::UnitVec3(toVec3(axis)), mobilizer_axis);
}

// An Origin: x_parent = Rz(yaw) Ry(pitch) Rx(roll) x_child + xyz.
SimTK::Transform toTransform(const Origin& o) {
  return SimTK::Transform(SimTK::Rotation(SimTK::BodyRotationSequence, o.rpy[2], SimTK::ZAxis,
                                          o.rpy[1], SimTK::YAxis, o.rpy[0], SimTK::XAxis),
                          toVec3(o.xyz));
}

}  // namespace

WalkerModel::WalkerModel(const Morphology& m, Mechanics mechanics)
    : morph_(m), mechanics_(mechanics), matter_(system_), forces_(system_),
      gravity_(forces_, matter_, -SimTK::ZAxis, kGravity) {
  if (auto issues = validateMorphology(m); !issues.empty())
    throw MorphologyError(m.name.empty() ? "<morphology>" : m.name, std::move(issues));
  robot_ = toRobot(m);
  build();
}

void WalkerModel::build() {
  const Robot& r = robot_;
  // Simbody's contact subsystems stay empty: the robot's contact is the ground contact
  // below, computed in closed form (a tracker would sweep every surface on every
  // evaluation).  A legged system's description carries them for Systems built otherwise.
  tracker_ = std::make_unique<SimTK::ContactTrackerSubsystem>(system_);
  contact_ = std::make_unique<SimTK::CompliantContactSubsystem>(system_, *tracker_);

  // The tree: the first body floats; every other one hangs off its parent on a Pin
  // (revolute, continuous) or a Slider (prismatic) whose F and M frames are the joint frame
  // turned so that the mobilizer's own axis (Pin: z, Slider: x) is the joint's axis.
  std::vector<SimTK::MobilizedBody> mobod(r.bodies.size());
  for (std::size_t i = 0; i < r.bodies.size(); ++i) {
    const RobotBody& b = r.bodies[i];
    SimTK::Body::Rigid body(massProperties(b.inertial));
    if (i == 0) {
      base_ = SimTK::MobilizedBody::Free(matter_.Ground(), SimTK::Transform(), body,
                                         SimTK::Transform());
      mobod[i] = base_;
    } else {
      const RobotJoint& j = b.joint;
      const bool slider = j.type == JointType::prismatic;
      const SimTK::Transform R(axisFrame(j.spec.axis, slider ? SimTK::CoordinateAxis(SimTK::XAxis)
                                                                    : SimTK::CoordinateAxis(SimTK::ZAxis)));
      const SimTK::Transform X_PF = toTransform(j.parent_frame) * R;
      const SimTK::Transform X_BM = toTransform(j.child_frame) * R;
      if (slider)
        mobod[i] = SimTK::MobilizedBody::Slider(mobod[b.parent], X_PF, body, X_BM);
      else
        mobod[i] = SimTK::MobilizedBody::Pin(mobod[b.parent], X_PF, body, X_BM);
    }
    body_masses_.push_back({mobod[i].getMobilizedBodyIndex(), b.inertial.mass,
                            toVec3(b.inertial.com)});
    mass_ += b.inertial.mass;
  }
  for (int k = 0; k < r.jointCount(); ++k) {
    const JointSpec& js = r.joint(k).spec;
    joints_.push_back({js.name, mobod[r.joint_bodies[k]].getMobilizedBodyIndex(), js.lower,
                       js.upper, js.torque_limit, js.speed_limit, js.stop_stiffness,
                       js.stop_dissipation});
  }

  for (const RobotFoot& f : r.feet)
    feet_.push_back({f.name, mobod[f.body].getMobilizedBodyIndex(), toVec3(f.centre), f.radius});

  // Fixed base: no ground to touch.  Rotation locked: the base's orientation held at the
  // identity by a non-working constraint torque.  Rigid feet: each foot's ground point held
  // by a Ball (placed by applyMechanics), and no ground to touch either.
  if (mechanics_ == Mechanics::fixed_base) return;
  if (mechanics_ == Mechanics::rigid_feet) {
    for (const RobotFoot& f : r.feet)
      foot_balls_.emplace_back(matter_.updGround(), SimTK::Vec3(0), mobod[f.body], toVec3(f.centre));
    return;
  }
  if (mechanics_ == Mechanics::rotation_locked)
    SimTK::Constraint::ConstantOrientation(matter_.updGround(), SimTK::Rotation(), base_,
                                           SimTK::Rotation());
  // The ground contact (system/ground_contact.hpp): the sphere feet, and the whole-body
  // contact of every body without a foot, whose Hertz spheres (groundContactSpheres: its
  // shapes, or the box of its inertia) have the feet's material; the host books the
  // ground's work on them as W_body.  Only the ground touches the robot: its bodies never
  // collide with each other.
  std::vector<host::GroundSphere> spheres;
  for (const host::Foot& f : feet_) spheres.push_back({f.body, f.centre_B, f.radius});
  for (const ContactSphere& c : groundContactSpheres(r))
    spheres.push_back({mobod[c.body].getMobilizedBodyIndex(),
                       SimTK::Vec3(c.centre.x(), c.centre.y(), c.centre.z()), c.radius});
  const auto& c = morph_.contact;
  ground_contact_ = new host::GroundContact(
      forces_,
      {c.stiffness, c.dissipation, c.static_friction, c.dynamic_friction, c.viscous_friction,
       c.transition_velocity},
      morph_.ground.height, std::move(spheres));
  SimTK::Force::Custom(forces_, ground_contact_);
}

host::LeggedSystem WalkerModel::legged() {
  host::LeggedSystem d{system_, forces_, *contact_, *tracker_, base_.getMobilizedBodyIndex()};
  d.joints = joints_;
  d.feet = feet_;
  d.bodies = body_masses_;
  for (const SimTK::Constraint::Ball& b : foot_balls_)
    d.foot_constraints.push_back(b.getConstraintIndex());
  d.posture = morph_.posture;
  d.gravity = kGravity;
  d.ground_height = morph_.ground.height;
  d.ground_contact = ground_contact_;
  return d;
}

const SimTK::State& WalkerModel::finalize() {
  if (finalized_) return default_state_;
  default_state_ = system_.realizeTopology();
  nu_ = default_state_.getNU();
  base_u_ = base_.getFirstUIndex(default_state_);
  for (host::ActuatedJoint& j : joints_) {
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
  if (mechanics_ == Mechanics::rotation_locked && (roll != 0 || pitch != 0 || yaw != 0))
    throw std::invalid_argument(
        "setPose: roll, pitch, yaw = " + std::to_string(roll) + ", " + std::to_string(pitch) +
        ", " + std::to_string(yaw) +
        " with the base's rotation locked: expected 0, 0, 0 (the constraint's orientation)");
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
  const std::vector<double> bottoms = footBottoms(s);
  const double lowest = *std::min_element(bottoms.begin(), bottoms.end());
  base_.setQToFitTransform(
      s, SimTK::Transform(R, SimTK::Vec3(0, 0, morph_.ground.height - lowest + clearance - penetration)));
  system_.realize(s, SimTK::Stage::Position);
}

std::vector<double> WalkerModel::footBottoms(const SimTK::State& s) const {
  std::vector<double> z;
  for (const host::Foot& f : feet_)
    z.push_back(matter_.getMobilizedBody(f.body).findStationLocationInGround(s, f.centre_B)[2] -
                f.radius);
  return z;
}

std::vector<double> WalkerModel::footClearances(const SimTK::State& s) const {
  std::vector<double> gaps = footBottoms(s);
  for (double& z : gaps) z -= morph_.ground.height;
  return gaps;
}

double WalkerModel::staticPenetration() const {
  // Hertz sphere on a plane: F = 4/3 E* sqrt(r) x^(3/2), with the feet's radius (their mean
  // when they differ).
  const double F = mass_ * kGravity / footCount();
  double r = feet_.front().radius, sum = 0;
  for (const host::Foot& f : feet_) sum += f.radius;
  for (const host::Foot& f : feet_)
    if (f.radius != r) r = sum / footCount();
  return std::pow(3.0 * F / (4.0 * morph_.contact.stiffness * std::sqrt(r)), 2.0 / 3.0);
}

SimTK::State WalkerModel::standingState() const {
  if (!finalized_) throw std::logic_error("WalkerModel::standingState() before finalize()");
  SimTK::State s = default_state_;
  // Rigid feet: no ground to press into; the feet touch it.
  setPose(s, morph_.posture, 0, 0, 0, 0,
          mechanics_ == Mechanics::rigid_feet ? 0.0 : staticPenetration());
  return s;
}

void WalkerModel::applyMechanics(SimTK::State& s) const {
  if (mechanics_ == Mechanics::rigid_feet) {
    // Each Ball holds its foot sphere's centre where it is now (satisfied exactly at this
    // pose), then the speeds are projected onto the constraints (the centres at rest), to
    // well below any integrator's tolerance.  The centre, not the touching point: the
    // centre is the same material point at every pose, so an equilibrium solved on these
    // constraints is still one when they are placed again at its pose.
    system_.realize(s, SimTK::Stage::Position);
    std::vector<SimTK::Vec3> centres;  // all first: placing a Ball invalidates the positions
    for (const host::Foot& f : feet_)
      centres.push_back(matter_.getMobilizedBody(f.body).findStationLocationInGround(s, f.centre_B));
    for (std::size_t i = 0; i < foot_balls_.size(); ++i)
      foot_balls_[i].setPointOnBody1(s, centres[i]);
    system_.realize(s, SimTK::Stage::Position);
    system_.projectU(s, 1e-12);
    system_.realize(s, SimTK::Stage::Velocity);
    return;
  }
  if (mechanics_ != Mechanics::fixed_base) return;
  base_.lock(s, SimTK::Motion::Position);
  system_.realize(s, SimTK::Stage::Position);
}

double WalkerModel::gravityPotential(const SimTK::State& s) const {
  return mass_ * kGravity *
         (matter_.calcSystemMassCenterLocationInGround(s)[2] - morph_.ground.height);
}

}  // namespace walker::model
