#include <walker/model/robot.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace walker::model {

std::vector<std::string> Robot::jointNames() const {
  std::vector<std::string> names;
  for (int k = 0; k < jointCount(); ++k) names.push_back(joint(k).spec.name);
  return names;
}

int Robot::jointIndex(const std::string& name) const {
  for (int k = 0; k < jointCount(); ++k)
    if (joint(k).spec.name == name) return k;
  return -1;
}

int Robot::bodyIndex(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}

double Robot::totalMass() const {
  double m = 0;
  for (const RobotBody& b : bodies) m += b.inertial.mass;
  return m;
}

Eigen::Matrix3d rotation(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d transform(const Origin& o) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation(o.rpy);
  X.translation() = Eigen::Vector3d(o.xyz[0], o.xyz[1], o.xyz[2]);
  return X;
}

Vec3 rpyOf(const Eigen::Matrix3d& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p, R(2,1) = cos p sin r, R(2,2) = cos p cos r,
  // R(1,0) = sin y cos p, R(0,0) = cos y cos p.
  const double p = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (std::abs(R(2, 0)) < 1 - 1e-12)
    return {std::atan2(R(2, 1), R(2, 2)), p, std::atan2(R(1, 0), R(0, 0))};
  // Gimbal lock: only roll - yaw (or roll + yaw) is defined; take yaw = 0.
  return {std::atan2(-R(1, 2), R(1, 1)), p, 0.0};
}

Eigen::Isometry3d jointMotion(const RobotJoint& j, double q) {
  const Eigen::Vector3d a(j.spec.axis[0], j.spec.axis[1], j.spec.axis[2]);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (j.type == JointType::prismatic)
    X.translation() = q * a;
  else
    X.linear() = Eigen::AngleAxisd(q, a).toRotationMatrix();
  return X;
}

std::vector<int> footChain(const Robot& r, int foot) {
  std::vector<int> chain;
  for (int b = r.feet.at(foot).body; b > 0; b = r.bodies[b].parent)
    chain.push_back(static_cast<int>(
        std::find(r.joint_bodies.begin(), r.joint_bodies.end(), b) - r.joint_bodies.begin()));
  std::reverse(chain.begin(), chain.end());
  return chain;
}

std::vector<Eigen::Isometry3d> bodyPoses(const Robot& r, const std::vector<double>& q) {
  if (static_cast<int>(q.size()) != r.jointCount())
    throw std::invalid_argument("bodyPoses: " + std::to_string(q.size()) +
                                " joint values given, the robot has " +
                                std::to_string(r.jointCount()) + " joints");
  std::vector<double> q_body(r.bodies.size(), 0.0);
  for (int k = 0; k < r.jointCount(); ++k) q_body[r.joint_bodies[k]] = q[k];
  std::vector<Eigen::Isometry3d> X(r.bodies.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 1; i < r.bodies.size(); ++i) {
    const RobotBody& b = r.bodies[i];
    X[i] = X[b.parent] * transform(b.joint.parent_frame) * jointMotion(b.joint, q_body[i]) *
           transform(b.joint.child_frame).inverse();
  }
  return X;
}

}  // namespace walker::model
