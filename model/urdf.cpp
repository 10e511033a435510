// URDF export of a model file (see urdf.hpp), through its Robot description (toRobot).
//
// A URDF link frame is its joint's frame: a joint rotates its child about the axis through
// the child link's origin.  A Robot body whose joint frame is not its body frame (the
// walker's rear and front trunk segments: their joints sit at child_point) is therefore
// written in its joint frame: its inertial, its visuals, its feet and the origins of its
// children's joints are re-expressed there.  Everything else is written as it is:
//  - trunk joint: xyz = parent_point (the joint's place in the middle segment);
//  - hip yaw:     xyz = mount position in the segment's link frame, rpy = (0, 0, mount yaw);
//  - hip pitch:   xyz = (coxa length, 0, 0);  knee: xyz = (femur length, 0, 0).
// Numbers are printed in the shortest form that reads back bit for bit.
#include <walker/model/urdf.hpp>

#include <charconv>
#include <cmath>
#include <sstream>

#include <walker/io/files.hpp>

namespace walker::model {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

/// The shortest text that reads back as exactly `x`.
std::string num(double x) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

std::string vecText(const Vec3& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }

/// Escapes a string for an XML attribute value.
std::string xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string originXml(const Origin& o) {
  return "<origin xyz=\"" + vecText(o.xyz) + "\" rpy=\"" + vecText(o.rpy) + "\"/>";
}

/// A visual or collision element of a link.
struct Shape {
  const char* kind;      ///< "visual" or "collision"
  Origin origin;         ///< in the body frame
  std::string geometry;  ///< the <geometry> content
};

bool hasRotation(const Origin& o) { return o.rpy != Vec3{0, 0, 0}; }

/// `o` (a frame in body frame B) re-expressed in the joint frame J, where X_BJ = c.
/// A pure translation c keeps the rotation's rpy text exactly.
Origin inFrame(const Origin& c, const Origin& o) {
  if (!hasRotation(c))
    return {{o.xyz[0] - c.xyz[0], o.xyz[1] - c.xyz[1], o.xyz[2] - c.xyz[2]}, o.rpy};
  const Eigen::Isometry3d X = transform(c).inverse() * transform(o);
  return {toVec3(X.translation()), rpyOf(X.linear())};
}

/// Mass properties re-expressed in J (X_BJ = c): the centre of mass moves, the inertia
/// about it turns with the axes.
BodySpec inFrame(const Origin& c, const BodySpec& b) {
  BodySpec out = b;
  if (!hasRotation(c)) {
    out.com = inFrame(c, Origin{b.com, {0, 0, 0}}).xyz;
    return out;
  }
  const Eigen::Matrix3d R = rotation(c.rpy);
  out.com = toVec3(R.transpose() * (toEigen(b.com) - toEigen(c.xyz)));
  const Inertia& i = b.inertia;
  Eigen::Matrix3d I;
  I << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
  const Eigen::Matrix3d J = R.transpose() * I * R;
  out.inertia = {J(0, 0), J(1, 1), J(2, 2), J(0, 1), J(0, 2), J(1, 2)};
  return out;
}

/// Moves every body frame onto its joint frame (child_frame = identity), re-expressing
/// what is attached to it.
void jointFramesAsBodyFrames(Robot& r, std::vector<std::vector<Shape>>& shapes) {
  for (std::size_t i = 1; i < r.bodies.size(); ++i) {
    const Origin c = r.bodies[i].joint.child_frame;
    if (c.xyz == Vec3{0, 0, 0} && !hasRotation(c)) continue;
    r.bodies[i].inertial = inFrame(c, r.bodies[i].inertial);
    for (Shape& s : shapes[i]) s.origin = inFrame(c, s.origin);
    for (RobotFoot& f : r.feet)
      if (f.body == static_cast<int>(i)) f.centre = inFrame(c, Origin{f.centre, {0, 0, 0}}).xyz;
    for (RobotBody& child : r.bodies)
      if (child.parent == static_cast<int>(i))
        child.joint.parent_frame = inFrame(c, child.joint.parent_frame);
    r.bodies[i].joint.child_frame = Origin{};
  }
}

void writeLink(std::ostream& os, const RobotBody& b, const std::vector<Shape>& shapes) {
  const Inertia& i = b.inertial.inertia;
  os << "  <link name=\"" << xml(b.name) << "\">\n"
     << "    <inertial>\n"
     << "      " << originXml(Origin{b.inertial.com, {0, 0, 0}}) << "\n"
     << "      <mass value=\"" << num(b.inertial.mass) << "\"/>\n"
     << "      <inertia ixx=\"" << num(i.ixx) << "\" ixy=\"" << num(i.ixy) << "\" ixz=\""
     << num(i.ixz) << "\" iyy=\"" << num(i.iyy) << "\" iyz=\"" << num(i.iyz) << "\" izz=\""
     << num(i.izz) << "\"/>\n"
     << "    </inertial>\n";
  for (const Shape& s : shapes)
    os << "    <" << s.kind << ">\n      " << originXml(s.origin) << "\n      <geometry>"
       << s.geometry << "</geometry>\n    </" << s.kind << ">\n";
  os << "  </link>\n";
}

void writeJoint(std::ostream& os, const RobotBody& b, const std::string& parent) {
  const RobotJoint& j = b.joint;
  os << "  <joint name=\"" << xml(j.spec.name) << "\" type=\"" << toString(j.type) << "\">\n"
     << "    <parent link=\"" << xml(parent) << "\"/>\n"
     << "    <child link=\"" << xml(b.name) << "\"/>\n"
     << "    " << originXml(j.parent_frame) << "\n"
     << "    <axis xyz=\"" << vecText(j.spec.axis) << "\"/>\n"
     << "    <limit ";
  if (j.type != JointType::continuous)
    os << "lower=\"" << num(j.spec.lower) << "\" upper=\"" << num(j.spec.upper) << "\" ";
  os << "effort=\"" << num(j.spec.torque_limit) << "\" velocity=\"" << num(j.spec.speed_limit)
     << "\"/>\n"
     << "  </joint>\n";
}

/// The walker's display shapes in its body frames (toRobot's body order): a box per trunk
/// segment, a cylinder along each link (URDF cylinders lie along z: turned onto x, centred
/// at mid-length).
void walkerVisuals(const Morphology& m, std::vector<std::vector<Shape>>& shapes) {
  const std::size_t segmentBody[3] = {1, 0, 2};  // rear, middle, front in toRobot's order
  for (std::size_t k = 0; k < 3; ++k)
    shapes[segmentBody[k]].push_back(
        {"visual", Origin{}, "<box size=\"" + vecText(m.walker().segments[k].size) + "\"/>"});
  std::size_t body = 3;
  for (const Leg& leg : m.walker().legs)
    for (const Link& link : leg.links)
      shapes[body++].push_back({"visual", Origin{{link.length / 2, 0, 0}, {0, kHalfPi, 0}},
                                "<cylinder radius=\"" + num(link.radius) + "\" length=\"" +
                                    num(link.length) + "\"/>"});
}

}  // namespace

std::string toUrdf(const Morphology& m) {
  Robot r = toRobot(m);
  std::vector<std::vector<Shape>> shapes(r.bodies.size());
  if (!m.isRobot()) walkerVisuals(m, shapes);
  // A robot's shapes as it was imported with them, visual and collision alike.
  for (std::size_t b = 0; b < r.bodies.size(); ++b)
    for (const BodyShape& s : r.bodies[b].shapes) {
      const std::string geometry =
          s.kind == ShapeKind::box        ? "<box size=\"" + vecText(s.size) + "\"/>"
          : s.kind == ShapeKind::cylinder ? "<cylinder radius=\"" + num(s.radius) + "\" length=\"" +
                                                num(s.length) + "\"/>"
                                          : "<sphere radius=\"" + num(s.radius) + "\"/>";
      shapes[b].push_back({"visual", s.origin, geometry});
      shapes[b].push_back({"collision", s.origin, geometry});
    }
  for (const RobotFoot& f : r.feet) {
    const std::string sphere = "<sphere radius=\"" + num(f.radius) + "\"/>";
    shapes[f.body].push_back({"visual", Origin{f.centre, {0, 0, 0}}, sphere});
    shapes[f.body].push_back({"collision", Origin{f.centre, {0, 0, 0}}, sphere});
  }
  jointFramesAsBodyFrames(r, shapes);

  std::ostringstream os;
  os << "<?xml version=\"1.0\"?>\n"
     << "<!-- Generated by walker::model::toUrdf.  The floating base (root link "
     << xml(r.bodies.front().name) << ") is implicit. -->\n"
     << "<robot name=\"" << xml(m.name) << "\">\n";
  for (std::size_t i = 0; i < r.bodies.size(); ++i) writeLink(os, r.bodies[i], shapes[i]);
  for (std::size_t i = 1; i < r.bodies.size(); ++i)
    writeJoint(os, r.bodies[i], r.bodies[r.bodies[i].parent].name);
  os << "</robot>\n";
  return os.str();
}

void writeUrdf(const Morphology& m, const std::string& path) {
  io::writeFileAtomically(path, toUrdf(m));
}

}  // namespace walker::model
