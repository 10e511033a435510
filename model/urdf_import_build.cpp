// URDF import: building the Robot, depth-first from the root, fixed joints merged
// (urdf_importer.hpp).
#include <walker/model/urdf_import.hpp>
#include <walker/model/urdf_importer.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <walker/model/json_model.hpp>

namespace walker::model::urdf_detail {

namespace {

Isometry toIsometry(const urdf::Pose& p) {
  Isometry X = Isometry::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

Origin toOrigin(const Isometry& X) { return {toVec3(X.translation()), rpyOf(X.linear())}; }
}  // namespace

void Importer::build(const urdf::ModelInterface& model, Robot& r) {
  addBody(r, root_, -1, nullptr, Isometry::Identity());
  placeLink(model, root_, 0, Isometry::Identity());
  visit(model, r, root_);  // depth-first, the children of a link in file order
  for (std::size_t b = 0; b < r.bodies.size(); ++b) r.bodies[b].shapes = shapes_[b];
  // Mass properties of the merged bodies.
  for (std::size_t b = 0; b < r.bodies.size(); ++b) {
    const std::vector<Part>& parts = parts_[b];
    double M = 0;
    Eigen::Vector3d first = Eigen::Vector3d::Zero();
    for (const Part& p : parts) M += p.m, first += p.m * p.c;
    if (!(M > 0)) {
      std::string also;
      for (const std::string& l : body_links_[b])
        if (l != r.bodies[b].name) also += (also.empty() ? "" : ", ") + quote(l);
      report(linkPath(r.bodies[b].name),
             also.empty() ? "<no inertial>" : "<no inertial, nor on the links fixed to it: " + also + ">",
             b == 0 ? "an <inertial> with a mass > 0 (the floating base needs mass)"
                    : "an <inertial> with a mass > 0 (a link on a joint needs mass)");
      continue;
    }
    const Eigen::Vector3d com = first / M;
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (const Part& p : parts) {
      const Eigen::Vector3d d = p.c - com;
      I += p.I + p.m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    BodySpec& s = r.bodies[b].inertial;
    s.mass = M;
    s.com = toVec3(com);
    s.inertia = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
  }
}

/// Depth-first from `root`, the children of a link in file order, with a stack of the
/// joints still to visit (no recursion: a chain of links is as long as the file allows).
void Importer::visit(const urdf::ModelInterface& model, Robot& r, const std::string& root) {
  std::map<std::string, std::vector<const XmlJoint*>> children;  // of a link, file order
  for (const XmlJoint& xj : joints_) children[xj.parent].push_back(&xj);
  std::vector<const XmlJoint*> stack;
  auto pushChildren = [&](const std::string& link) {
    const auto it = children.find(link);
    if (it != children.end()) stack.insert(stack.end(), it->second.rbegin(), it->second.rend());
  };
  pushChildren(root);
  while (!stack.empty()) {
    const XmlJoint& xj = *stack.back();
    stack.pop_back();
    const int body = body_of_.at(xj.parent);
    const Isometry X_BL = frame_in_body_.at(xj.parent);
    const urdf::JointConstSharedPtr j = model.getJoint(xj.name);
    const Isometry X_BJ = X_BL * toIsometry(j->parent_to_joint_origin_transform);
    if (j->type == urdf::Joint::FIXED) {
      merged_.push_back(xj.name);
      body_links_[body].push_back(xj.child);
      placeLink(model, xj.child, body, X_BJ);
    } else {
      const int child = addBody(r, xj.child, body, j.get(), X_BJ);
      placeLink(model, xj.child, child, Isometry::Identity());
    }
    pushChildren(xj.child);
  }
}

int Importer::addBody(Robot& r, const std::string& link, int parent, const urdf::Joint* j,
                      const Isometry& X_PJ) {
  RobotBody b;
  b.name = link;
  b.parent = parent;
  if (j) {
    RobotJoint& rj = b.joint;
    rj.spec.name = j->name;
    rj.type = j->type == urdf::Joint::PRISMATIC    ? JointType::prismatic
              : j->type == urdf::Joint::CONTINUOUS ? JointType::continuous
                                                   : JointType::revolute;
    Vec3 axis{j->axis.x, j->axis.y, j->axis.z};
    const double n = detail::norm(axis);
    for (double& a : axis) a /= n;
    rj.spec.axis = axis;
    if (rj.type == JointType::continuous) {
      rj.spec.lower = -std::numeric_limits<double>::infinity();
      rj.spec.upper = std::numeric_limits<double>::infinity();
    } else {
      rj.spec.lower = j->limits->lower;
      rj.spec.upper = j->limits->upper;
    }
    rj.spec.torque_limit = j->limits->effort;
    rj.spec.speed_limit = j->limits->velocity;
    rj.parent_frame = toOrigin(X_PJ);
  }
  r.bodies.push_back(std::move(b));
  const int index = static_cast<int>(r.bodies.size()) - 1;
  if (j) r.joint_bodies.push_back(index);
  parts_.emplace_back();
  shapes_.emplace_back();
  body_links_.push_back({link});
  return index;
}

/// Records where `link` sits in body `body` and adds its mass properties to the body's.
void Importer::placeLink(const urdf::ModelInterface& model, const std::string& link, int body,
                         const Isometry& X_BL) {
  body_of_[link] = body;
  frame_in_body_[link] = X_BL;
  const urdf::LinkConstSharedPtr l = model.getLink(link);
  placeShapes(*l, body, X_BL);
  if (!l->inertial || !(l->inertial->mass > 0)) return;
  const urdf::Inertial& in = *l->inertial;
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  detail::Rules rules(nullptr);
  rules.inertia(linkPath(link) + " <inertial> <inertia>",
                Inertia{in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz});
  for (JsonIssue& issue : rules.issues()) issues_.push_back(std::move(issue));
  const Isometry X_BI = X_BL * toIsometry(in.origin);
  parts_[body].push_back(
      {in.mass, X_BI.translation(), X_BI.linear() * I * X_BI.linear().transpose()});
}

/// The link's primitives (its <collision> elements, or its <visual> ones when it has no
/// collision) in its body's frame; meshes are counted, not kept.
void Importer::placeShapes(const urdf::Link& l, int body, const Isometry& X_BL) {
  std::vector<std::pair<urdf::Pose, urdf::GeometrySharedPtr>> found;
  for (const urdf::CollisionSharedPtr& c : l.collision_array)
    if (c && c->geometry) found.emplace_back(c->origin, c->geometry);
  if (found.empty())
    for (const urdf::VisualSharedPtr& v : l.visual_array)
      if (v && v->geometry) found.emplace_back(v->origin, v->geometry);
  for (const auto& [pose, g] : found) {
    BodyShape s;
    if (const auto box = std::dynamic_pointer_cast<urdf::Box>(g)) {
      s.kind = ShapeKind::box;
      s.size = {box->dim.x, box->dim.y, box->dim.z};
    } else if (const auto cyl = std::dynamic_pointer_cast<urdf::Cylinder>(g)) {
      s.kind = ShapeKind::cylinder;
      s.radius = cyl->radius;
      s.length = cyl->length;
    } else if (const auto sphere = std::dynamic_pointer_cast<urdf::Sphere>(g)) {
      s.kind = ShapeKind::sphere;
      s.radius = sphere->radius;
    } else {
      ++meshes_;
      continue;
    }
    const Isometry X_BS = X_BL * toIsometry(pose);
    s.origin = toOrigin(X_BS);
    shapes_[body].push_back(s);
  }
}

void Importer::feet(const urdf::ModelInterface& model, Robot& r) {
  if (opt_.feet.empty()) report("--feet", "<none>", "at least one foot link");
  std::set<std::string> seen;
  for (const std::string& name : opt_.feet) {
    if (!links_.count(name)) {
      report("--feet " + quote(name), quote(name),
             "a link of the URDF (" + detail::joinQuoted(link_order_) + ")");
      continue;
    }
    if (!seen.insert(name).second) {
      report("--feet " + quote(name), quote(name), "each foot link once");
      continue;
    }
    const int body = body_of_.at(name);
    const Isometry& X_BL = frame_in_body_.at(name);
    RobotFoot f{name, body, {0, 0, 0}, 0};
    const urdf::LinkConstSharedPtr l = model.getLink(name);
    for (const auto& c : l->collision_array)
      if (c && c->geometry && c->geometry->type == urdf::Geometry::SPHERE) {
        f.centre = toVec3(X_BL * toIsometry(c->origin).translation());
        f.radius = std::static_pointer_cast<urdf::Sphere>(c->geometry)->radius;
        notes_.push_back("foot " + name + ": its collision sphere, radius " + json::text(f.radius) + " m");
        break;
      }
    if (f.radius == 0) {
      if (!(opt_.foot_radius > 0)) {
        report(linkPath(name), "<no <collision> sphere>",
               "a <collision> sphere on a foot link, or --foot-radius R");
        continue;
      }
      f.centre = toVec3(X_BL.translation());
      f.radius = opt_.foot_radius;
      notes_.push_back("foot " + name + ": a sphere of --foot-radius " + json::text(f.radius) +
                       " m at the link's origin");
    }
    if (body_links_[body].front() != name)
      notes_.push_back("foot " + name + " is on body " + r.bodies[body].name +
                       " (the link is fixed to it)");
    r.feet.push_back(f);
  }
}

std::vector<double> Importer::posture(const Robot& r) {
  std::vector<double> q(r.jointCount(), 0.0);
  for (int k = 0; k < r.jointCount(); ++k) {
    const JointSpec& s = r.joint(k).spec;
    if (0 < s.lower || 0 > s.upper) {
      q[k] = 0 < s.lower ? s.lower : s.upper;
      clamped_.push_back(s.name + " = " + json::text(q[k]));
    }
  }
  for (const auto& [name, value] : opt_.posture) {
    const int k = r.jointIndex(name);
    if (k < 0) {
      report("--posture " + quote(name), quote(name),
             "a movable joint (" + detail::joinQuoted(r.jointNames()) + ")");
      continue;
    }
    const JointSpec& s = r.joint(k).spec;
    if (!(std::isfinite(value) && value >= s.lower && value <= s.upper))
      report("--posture " + quote(name), json::text(value),
             "a value within the joint's limits [" + json::text(s.lower) + ", " +
                 json::text(s.upper) + "]");
    q[k] = value;
    const std::string prefix = name + " = ";  // (a structured binding cannot be captured in C++17)
    clamped_.erase(std::remove_if(clamped_.begin(), clamped_.end(),
                                  [&prefix](const std::string& c) { return c.rfind(prefix, 0) == 0; }),
                   clamped_.end());
  }
  if (!clamped_.empty()) {
    std::string s;
    for (const std::string& c : clamped_) s += (s.empty() ? "" : ", ") + c;
    notes_.push_back("posture: 0 is outside the limits of " + s + " (the nearer limit)");
  }
  return q;
}

}  // namespace walker::model::urdf_detail
