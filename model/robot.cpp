#include <walker/model/robot.hpp>

#include <Eigen/Eigenvalues>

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

InertiaBox inertiaBox(const BodySpec& b) {
  InertiaBox box;
  if (!(b.mass > 0)) return box;
  const Inertia& i = b.inertia;
  Eigen::Matrix3d I;
  I << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  if (eig.info() != Eigen::Success || !I.allFinite()) return box;
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  const Eigen::Vector3d p = eig.eigenvalues();
  for (int a = 0; a < 3; ++a)
    box.size[a] = std::max(std::sqrt(std::max(6 * (p.sum() - 2 * p[a]) / b.mass, 0.0)), 1e-4);
  box.rotation = R;
  box.centre = Eigen::Vector3d(b.com[0], b.com[1], b.com[2]);
  box.valid = true;
  return box;
}

namespace {

// The spheres of a box of half-sides `half` placed by `pose` in the body frame: radius the
// smallest half-side, one in each distinct corner inset by it.
void boxSpheres(int body, const Eigen::Vector3d& half, const Eigen::Isometry3d& pose,
                std::vector<ContactSphere>& out) {
  const double r = half.minCoeff();
  if (!(r > 0)) return;
  const Eigen::Vector3d inset = half - Eigen::Vector3d::Constant(r);
  for (int corner = 0; corner < 8; ++corner) {
    Eigen::Vector3d c;
    bool duplicate = false;
    for (int a = 0; a < 3; ++a) {
      const bool minus = (corner >> a) & 1;
      if (minus && !(inset[a] > 0)) duplicate = true;  // the + corner's twin
      c[a] = minus ? -inset[a] : inset[a];
    }
    if (!duplicate) out.push_back({body, pose * c, r});
  }
}

}  // namespace

std::vector<ContactSphere> groundContactSpheres(const Robot& r) {
  std::vector<bool> has_foot(r.bodies.size(), false);
  for (const RobotFoot& f : r.feet)
    if (f.body >= 0 && f.body < static_cast<int>(r.bodies.size())) has_foot[f.body] = true;
  std::vector<ContactSphere> out;
  for (std::size_t b = 0; b < r.bodies.size(); ++b) {
    if (has_foot[b]) continue;
    const RobotBody& body = r.bodies[b];
    const int i = static_cast<int>(b);
    for (const BodyShape& s : body.shapes) {
      const Eigen::Isometry3d pose = transform(s.origin);
      switch (s.kind) {
        case ShapeKind::sphere: out.push_back({i, pose.translation(), s.radius}); break;
        case ShapeKind::box:
          boxSpheres(i, 0.5 * Eigen::Vector3d(s.size[0], s.size[1], s.size[2]), pose, out);
          break;
        case ShapeKind::cylinder:
          boxSpheres(i, Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length), pose, out);
          break;
      }
    }
    if (!body.shapes.empty()) continue;
    const InertiaBox box = inertiaBox(body.inertial);
    if (!box.valid) continue;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = box.rotation;
    pose.translation() = box.centre;
    boxSpheres(i, 0.5 * box.size, pose, out);
  }
  return out;
}

}  // namespace walker::model
