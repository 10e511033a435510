#include <walker/model/gait_geometry.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace walker::model {
namespace {

Eigen::Matrix3d rot(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, toEigen(axis).normalized()).toRotationMatrix();
}

/// Pose of trunk segment `segment` in the middle segment frame for trunk joint angles
/// q_rear, q_front: a trunk joint rotates its child about the axis through parent_point.
control::Pose segmentPose(const Morphology& m, const std::string& segment, double q_rear,
                          double q_front) {
  control::Pose X;
  for (int k = 0; k < 2; ++k) {
    const TrunkJoint& tj = m.walker().trunk_joints[k];
    if (tj.child != segment) continue;
    X.R = rot(tj.joint.axis, k == 0 ? q_rear : q_front);
    X.p = toEigen(tj.parent_point) - X.R * toEigen(tj.child_point);
  }
  return X;  // the middle segment: the identity
}

std::string text(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

/// The frame `x` is a pure translation along its x axis by length >= 0 (to 1e-9).
bool alongX(const Eigen::Isometry3d& x) {
  const Eigen::Vector3d p = x.translation();
  return (x.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
         std::abs(p.y()) < 1e-9 && std::abs(p.z()) < 1e-9 && p.x() > -1e-9;
}

/// A general robot's legs: the three joints nearest each foot, which must form a leg of
/// the walker's shape (see gait_geometry.hpp).
control::GaitGeometry robotGaitGeometry(const Morphology& m) {
  const Robot& r = m.robot();
  control::GaitGeometry g;
  g.name = m.name;
  g.posture = Eigen::Map<const Eigen::VectorXd>(m.posture.data(), m.jointCount());
  const std::vector<Eigen::Isometry3d> X = bodyPoses(r, m.posture);
  auto need = [&](const RobotFoot& f, const std::string& why) {
    return std::invalid_argument(
        "CrawlGait(" + m.name + "): foot " + f.name + ": " + why +
        "; the crawl needs three-joint legs of the walker's shape: hip yaw, hip pitch and knee "
        "joints nearest the foot, the hip pitch joint on the hip yaw's x axis, the knee on "
        "the hip pitch's, the foot sphere on the knee's, and no turn between them at zero "
        "angles");
  };
  for (const RobotFoot& f : r.feet) {
    if (f.radius != r.feet.front().radius)
      throw need(f, "its radius differs from foot " + r.feet.front().name + "'s");
    const std::vector<int> chain = footChain(r, static_cast<int>(&f - r.feet.data()));
    if (chain.size() < 3)
      throw need(f, "its chain to the floating base has only " + std::to_string(chain.size()) +
                        " joints");
    control::GaitLeg L;
    L.name = f.name;
    std::array<int, 3> body{};  // coxa, femur, tibia
    const auto inverse = [](const Origin& o) { return transform(o).inverse(); };
    for (int j = 0; j < 3; ++j) {
      L.joints[j] = chain[chain.size() - 3 + j];
      body[j] = r.joint_bodies[L.joints[j]];
      const RobotJoint& rj = r.bodies[body[j]].joint;
      if (rj.type == JointType::prismatic)
        throw need(f, "joint " + rj.spec.name + " is prismatic");
      L.joint_names[j] = rj.spec.name;
      L.axis[j] = Eigen::Vector3d(rj.spec.axis[0], rj.spec.axis[1], rj.spec.axis[2]);
      L.lower[j] = rj.spec.lower;
      L.upper[j] = rj.spec.upper;
    }
    const Eigen::Isometry3d mount =
        X[r.bodies[body[0]].parent] * transform(r.bodies[body[0]].joint.parent_frame);
    L.mount.R = mount.linear();
    L.mount.p = mount.translation();
    // Each link: from its joint frame to the next joint's frame (the foot centre last).
    for (int j = 0; j < 3; ++j) {
      const Eigen::Isometry3d in_body = inverse(r.bodies[body[j]].joint.child_frame);
      const Eigen::Isometry3d next =
          j < 2 ? in_body * transform(r.bodies[body[j + 1]].joint.parent_frame)
                : in_body * Eigen::Translation3d(f.centre[0], f.centre[1], f.centre[2]);
      if (!alongX(next))
        throw need(f, (j < 2 ? "joint " + r.bodies[body[j + 1]].joint.spec.name
                             : std::string("the foot centre")) +
                          " sits at " + text(next.translation()) + " in the frame of joint " +
                          L.joint_names[j] +
                          (next.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9)
                               ? ", off its x axis"
                               : ", turned against it"));
      L.length[j] = std::max(0.0, next.translation().x());
    }
    g.legs.push_back(std::move(L));
  }
  g.foot_radius = r.feet.empty() ? 0 : r.feet.front().radius;
  return g;
}

}  // namespace

control::GaitGeometry gaitGeometry(const Morphology& m) {
  if (auto issues = validateMorphology(m); !issues.empty())
    throw MorphologyError(m.name.empty() ? "<morphology>" : m.name, std::move(issues));
  if (m.isRobot()) return robotGaitGeometry(m);
  control::GaitGeometry g;
  g.name = m.name;
  g.posture = Eigen::Map<const Eigen::VectorXd>(m.posture.data(), m.jointCount());
  g.foot_radius = m.walker().foot_radius;
  const int n_legs = static_cast<int>(m.walker().legs.size());
  const double q_rear = m.posture[3 * n_legs], q_front = m.posture[3 * n_legs + 1];
  for (int i = 0; i < n_legs; ++i) {
    const Leg& leg = m.walker().legs[i];
    control::GaitLeg L;
    L.name = leg.name;
    const control::Pose seg = segmentPose(m, leg.segment, q_rear, q_front);
    L.mount.R = seg.R * Eigen::AngleAxisd(leg.mount_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    L.mount.p = seg.p + seg.R * toEigen(leg.mount_position);
    for (int j = 0; j < 3; ++j) {
      L.joints[j] = 3 * i + j;
      L.joint_names[j] = leg.joints[j].name;
      L.length[j] = leg.links[j].length;
      L.axis[j] = toEigen(leg.joints[j].axis);
      L.lower[j] = leg.joints[j].lower;
      L.upper[j] = leg.joints[j].upper;
    }
    g.legs.push_back(std::move(L));
  }
  return g;
}

}  // namespace walker::model
