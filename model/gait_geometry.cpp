#include "model/gait_geometry.hpp"

#include <Eigen/Geometry>

namespace walker::model {
namespace {

Eigen::Vector3d vec(const Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Eigen::Matrix3d rot(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, vec(axis).normalized()).toRotationMatrix();
}

/// Pose of trunk segment `segment` in the middle segment frame for trunk joint angles
/// q_rear, q_front: a trunk joint rotates its child about the axis through parent_point.
control::Pose segmentPose(const Morphology& m, const std::string& segment, double q_rear,
                          double q_front) {
  control::Pose X;
  for (int k = 0; k < 2; ++k) {
    const TrunkJoint& tj = m.trunk_joints[k];
    if (tj.child != segment) continue;
    X.R = rot(tj.joint.axis, k == 0 ? q_rear : q_front);
    X.p = vec(tj.parent_point) - X.R * vec(tj.child_point);
  }
  return X;  // the middle segment: the identity
}

}  // namespace

control::GaitGeometry gaitGeometry(const Morphology& m) {
  if (auto issues = validateMorphology(m); !issues.empty())
    throw MorphologyError(m.name.empty() ? "<morphology>" : m.name, std::move(issues));
  control::GaitGeometry g;
  g.name = m.name;
  g.posture = Eigen::Map<const Eigen::VectorXd>(m.posture.data(), m.jointCount());
  g.foot_radius = m.foot_radius;
  const int n_legs = static_cast<int>(m.legs.size());
  const double q_rear = m.posture[3 * n_legs], q_front = m.posture[3 * n_legs + 1];
  for (int i = 0; i < n_legs; ++i) {
    const Leg& leg = m.legs[i];
    control::GaitLeg L;
    L.name = leg.name;
    const control::Pose seg = segmentPose(m, leg.segment, q_rear, q_front);
    L.mount.R = seg.R * Eigen::AngleAxisd(leg.mount_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    L.mount.p = seg.p + seg.R * vec(leg.mount_position);
    for (int j = 0; j < 3; ++j) {
      L.joints[j] = 3 * i + j;
      L.joint_names[j] = leg.joints[j].name;
      L.length[j] = leg.links[j].length;
      L.axis[j] = vec(leg.joints[j].axis);
      L.lower[j] = leg.joints[j].lower;
      L.upper[j] = leg.joints[j].upper;
    }
    g.legs.push_back(std::move(L));
  }
  return g;
}

}  // namespace walker::model
