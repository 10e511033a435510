// URDF import (see urdf_import.hpp).  Two passes over the same text: TinyXML (which urdfdom
// itself uses) for what urdfdom does not keep or silently defaults (the file order of the
// joints, whether an attribute is present, whether a link has two parents), then urdfdom
// for the values (poses, axes, limits, inertials, collision spheres).
#include <walker/model/urdf_import.hpp>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <walker/io/files.hpp>
#include <walker/model/json_model.hpp>

namespace walker::model {
namespace {

using Isometry = Eigen::Isometry3d;

std::string quote(const std::string& s) { return json::text(s); }
std::string linkPath(const std::string& name) { return "link " + quote(name); }
std::string jointPath(const std::string& name) { return "joint " + quote(name); }

std::string attributeText(const TiXmlElement* e, const char* name) {
  const char* v = e ? e->Attribute(name) : nullptr;
  return v ? quote(v) : "<missing>";
}

/// The numbers of an attribute ("1 2 3"), if it holds exactly `n` finite numbers.
std::optional<std::vector<double>> numbers(const TiXmlElement* e, const char* name,
                                           std::size_t n) {
  const char* v = e ? e->Attribute(name) : nullptr;
  if (!v) return std::nullopt;
  std::vector<double> out;
  const char* p = v;
  while (true) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
    if (!*p) break;
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(p, &end);
    if (end == p || errno == ERANGE || !std::isfinite(x)) return std::nullopt;
    out.push_back(x);
    p = end;
  }
  if (out.size() != n) return std::nullopt;
  return out;
}

/// How deep the elements of XML text nest, found by a scan that does not parse it, for a
/// limit that must hold before TinyXML (whose parser recurses once per level) sees the text.
/// An element's opening tag ('<' and a letter, '_' or a byte >= 0x7F, as TinyXML tells
/// one) goes a level down unless it ends in "/>", "</" up; comments (to "-->"), CDATA (to
/// "]]>") and quoted attribute values are skipped, as TinyXML skips them; anything else
/// after '<' ("<!DOCTYPE", "<?pi", "<1") ends at its first '>', where TinyXML ends it.  The
/// one construct TinyXML reads differently, an XML declaration (its quoted values may hold
/// '>'), is refused inside an element.  So the count is at least the depth TinyXML reaches.
struct XmlScan {
  int deepest = 0;
  int first_too_deep = 0;  ///< the line where level kMaxUrdfDepth + 1 opens, or 0
  int declaration = 0;     ///< the line of a "<?xml" inside an element, or 0
};

XmlScan xmlDepth(const std::string& t) {
  XmlScan scan;
  int depth = 0, line = 1;
  const std::size_t n = t.size();
  auto skipTo = [&](std::size_t from, const char* end) {  // the index after `end`, or n
    const std::size_t at = t.find(end, from);
    const std::size_t stop = at == std::string::npos ? n : at + std::strlen(end);
    line += static_cast<int>(std::count(t.begin() + from, t.begin() + stop, '\n'));
    return stop;
  };
  auto startsElement = [](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || u == '_' || u >= 0x7F;
  };
  for (std::size_t i = 0; i < n;) {
    if (t[i] != '<') {
      if (t[i] == '\n') ++line;
      ++i;
      continue;
    }
    if (t.compare(i, 4, "<!--") == 0) {
      i = skipTo(i, "-->");
    } else if (t.compare(i, 9, "<![CDATA[") == 0) {
      i = skipTo(i, "]]>");
    } else if (t.compare(i, 2, "</") == 0) {
      if (depth > 0) --depth;
      i = skipTo(i, ">");
    } else if (i + 1 < n && startsElement(t[i + 1])) {
      const int at_line = line;
      std::size_t j = i + 1;
      char quote = 0;
      for (; j < n; ++j) {
        const char c = t[j];
        if (c == '\n') ++line;
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      if (!(j < n && t[j - 1] == '/')) {
        scan.deepest = std::max(scan.deepest, ++depth);
        if (depth == kMaxUrdfDepth + 1 && scan.first_too_deep == 0) scan.first_too_deep = at_line;
      }
      i = j + 1;
    } else {
      if (depth > 0 && scan.declaration == 0 && i + 5 <= n && t.compare(i, 2, "<?") == 0 &&
          std::tolower(static_cast<unsigned char>(t[i + 2])) == 'x' &&
          std::tolower(static_cast<unsigned char>(t[i + 3])) == 'm' &&
          std::tolower(static_cast<unsigned char>(t[i + 4])) == 'l')
        scan.declaration = line;
      i = skipTo(i, ">");
    }
  }
  return scan;
}

struct XmlJoint {
  std::string name, type, parent, child;
  const TiXmlElement* element;
};

/// urdfdom reports through console_bridge: keep its messages for our error, off stderr.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  CaptureLog() { console_bridge::useOutputHandler(this); }
  ~CaptureLog() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

Isometry toIsometry(const urdf::Pose& p) {
  Isometry X = Isometry::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

Vec3 toVec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

Origin toOrigin(const Isometry& X) { return {toVec3(X.translation()), rpyOf(X.linear())}; }

class Importer {
 public:
  Importer(const UrdfImportOptions& opt, std::string source)
      : opt_(opt), source_(std::move(source)) {}

  UrdfImport run(const std::string& text) {
    if (text.size() > kMaxUrdfBytes)
      fail("<document>", "<" + std::to_string(text.size()) + " bytes of text>",
           "at most " + std::to_string(kMaxUrdfBytes) + " bytes of URDF");
    const XmlScan scan = xmlDepth(text);
    if (scan.deepest > kMaxUrdfDepth)
      fail("line " + std::to_string(scan.first_too_deep),
           "<elements nested " + std::to_string(scan.deepest) + " levels deep (level " +
               std::to_string(kMaxUrdfDepth + 1) + " opens on this line)>",
           "XML elements nested at most " + std::to_string(kMaxUrdfDepth) + " levels deep");
    if (scan.declaration)
      fail("line " + std::to_string(scan.declaration),
           "<an <?xml ...?> declaration inside an element>",
           "an XML declaration only before the <robot> element");
    TiXmlDocument doc;
    doc.Parse(text.c_str());
    if (doc.Error())
      fail("line " + std::to_string(doc.ErrorRow()) + ", column " + std::to_string(doc.ErrorCol()),
           "<" + std::string(doc.ErrorDesc()) + ">", "well-formed XML");
    const TiXmlElement* robot = doc.RootElement();
    if (!robot || std::strcmp(robot->Value(), "robot") != 0)
      fail("<document>", robot ? "<" + std::string(robot->Value()) + ">" : "<empty>",
           "a <robot> element");
    checkSize(robot);
    readXml(robot);
    checkTree();
    for (const XmlJoint& j : joints_) checkJoint(j);
    for (const auto& [name, e] : links_) checkInertial(name, e);
    throwIfIssues();

    urdf::ModelInterfaceSharedPtr model;
    {
      CaptureLog capture;
      model = urdf::parseURDF(text);
      if (!model) fail("<robot>", "<urdfdom: " + capture.messages + ">", "a URDF that urdfdom reads");
    }
    UrdfImport out;
    out.model.name = !opt_.name.empty() ? opt_.name
                     : robot->Attribute("name") && *robot->Attribute("name") ? robot->Attribute("name")
                                                                              : "imported";
    if (!isSafeName(out.model.name))
      fail(opt_.name.empty() ? "<robot name>" : "--name", quote(out.model.name),
           std::string("a name of ") + kSafeNameRule);
    Robot& r = out.model.body.emplace<Robot>();
    build(*model, r);
    feet(*model, r);
    throwIfIssues();
    out.model.posture = posture(r);
    out.model.contact = opt_.contact;
    out.model.ground = opt_.ground;
    out.model.description = description();
    throwIfIssues();
    validate(out.model);
    out.notes = std::move(notes_);
    return out;
  }

 private:
  void report(std::string path, std::string value, std::string expected) {
    issues_.push_back({std::move(path), std::move(value), std::move(expected)});
  }
  [[noreturn]] void fail(std::string path, std::string value, std::string expected) {
    report(std::move(path), std::move(value), std::move(expected));
    throw MorphologyError(source_, issues_);
  }
  void throwIfIssues() {
    if (!issues_.empty()) throw MorphologyError(source_, issues_);
  }

  // -------------------------------------------------------------------------------
  // The XML: names, file order, presence of what urdfdom would default

  /// At most limits::kMaxBodies links and kMaxJoints joints, before anything walks them.
  void checkSize(const TiXmlElement* robot) {
    std::size_t links = 0, joints = 0;
    for (const TiXmlElement* e = robot->FirstChildElement("link"); e;
         e = e->NextSiblingElement("link"))
      ++links;
    for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
         e = e->NextSiblingElement("joint"))
      ++joints;
    if (links > static_cast<std::size_t>(limits::kMaxBodies))
      report("<robot>", "<" + std::to_string(links) + " links>",
             "at most " + std::to_string(limits::kMaxBodies) + " <link> elements");
    if (joints > static_cast<std::size_t>(limits::kMaxJoints))
      report("<robot>", "<" + std::to_string(joints) + " joints>",
             "at most " + std::to_string(limits::kMaxJoints) + " <joint> elements");
    throwIfIssues();
  }

  void readXml(const TiXmlElement* robot) {
    int k = 0;
    for (const TiXmlElement* e = robot->FirstChildElement("link"); e;
         e = e->NextSiblingElement("link"), ++k) {
      const char* name = e->Attribute("name");
      if (!name || !*name)
        report("link #" + std::to_string(k + 1), attributeText(e, "name"), "a name");
      else if (!isSafeName(name))
        report("link #" + std::to_string(k + 1) + " name", quote(name),
               std::string("a name of ") + kSafeNameRule);
      else if (links_.count(name))
        report(linkPath(name), "<a second link of that name>", "unique link names");
      else {
        links_[name] = e;
        link_order_.push_back(name);
      }
    }
    k = 0;
    std::set<std::string> names;
    for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
         e = e->NextSiblingElement("joint"), ++k) {
      XmlJoint j{e->Attribute("name") ? e->Attribute("name") : "",
                 e->Attribute("type") ? e->Attribute("type") : "", "", "", e};
      const std::string path = j.name.empty() ? "joint #" + std::to_string(k + 1) : jointPath(j.name);
      if (j.name.empty()) report(path, attributeText(e, "name"), "a name");
      else if (!isSafeName(j.name))
        report("joint #" + std::to_string(k + 1) + " name", quote(j.name),
               std::string("a name of ") + kSafeNameRule);
      else if (!names.insert(j.name).second)
        report(path, "<a second joint of that name>", "unique joint names");
      const TiXmlElement* parent = e->FirstChildElement("parent");
      const TiXmlElement* child = e->FirstChildElement("child");
      j.parent = parent && parent->Attribute("link") ? parent->Attribute("link") : "";
      j.child = child && child->Attribute("link") ? child->Attribute("link") : "";
      for (const auto& [end, link] : {std::pair{"parent", &j.parent}, {"child", &j.child}})
        if (!links_.count(*link))
          report(path + " <" + end + " link>", link->empty() ? "<missing>" : quote(*link),
                 "the name of a link of the file");
      joints_.push_back(std::move(j));
    }
    if (links_.empty()) report("<robot>", "<no links>", "at least one link");
  }

  /// One tree: every link the child of at most one joint, one root, no cycle.
  void checkTree() {
    std::map<std::string, std::vector<const XmlJoint*>> parents;
    for (const XmlJoint& j : joints_)
      if (links_.count(j.child) && links_.count(j.parent)) parents[j.child].push_back(&j);
    bool loops = false;
    for (const auto& [link, js] : parents)
      if (js.size() > 1) {
        std::vector<std::string> names;
        for (const XmlJoint* j : js) names.push_back(j->name);
        report(linkPath(link), "<the child of joints " + detail::joinQuoted(names) + ">",
               "the child of one joint (this is a closed loop; a URDF robot is a tree)");
        loops = true;
      }
    if (loops || !issues_.empty()) return;
    std::vector<std::string> roots;
    for (const std::string& l : link_order_)
      if (!parents.count(l)) roots.push_back(l);
    if (roots.size() > 1) {
      report("<robot>", "<root links " + detail::joinQuoted(roots) + ">",
             "one root link (the floating base): every other link the child of a joint");
      return;
    }
    // Every link reached from the root; an unreached one lies on a cycle of parents.
    std::set<std::string> reached;
    if (!roots.empty()) {
      root_ = roots.front();
      std::vector<std::string> stack{root_};
      while (!stack.empty()) {
        const std::string l = stack.back();
        stack.pop_back();
        reached.insert(l);
        for (const XmlJoint& j : joints_)
          if (j.parent == l) stack.push_back(j.child);
      }
    }
    for (const std::string& start : link_order_) {
      if (reached.count(start)) continue;
      std::vector<std::string> cycle;
      std::string l = start;
      std::set<std::string> seen;
      while (seen.insert(l).second) l = parents.at(l).front()->parent;
      const std::string first = l;
      do {
        cycle.push_back(parents.at(l).front()->name);
        l = parents.at(l).front()->parent;
      } while (l != first);
      std::reverse(cycle.begin(), cycle.end());
      report(jointPath(cycle.front()), "<a closed loop through joints " + detail::joinQuoted(cycle) + ">",
             "a tree of links (no cycle)");
      return;
    }
  }

  void checkJoint(const XmlJoint& j) {
    const std::string path = jointPath(j.name);
    const TiXmlElement* e = j.element;
    static const std::set<std::string> kMovable{"revolute", "continuous", "prismatic"};
    if (j.type == "fixed") return;
    if (!kMovable.count(j.type)) {
      report(path + " type", attributeText(e, "type"),
             j.type == "floating" || j.type == "planar"
                 ? "revolute, continuous, prismatic or fixed (only the root link floats)"
                 : "revolute, continuous, prismatic or fixed");
      return;
    }
    const TiXmlElement* axis = e->FirstChildElement("axis");
    const auto xyz = numbers(axis, "xyz", 3);
    if (!axis)
      report(path + " <axis>", "<missing>",
             "an <axis xyz=\"x y z\"> (urdfdom would take (1, 0, 0) without saying so)");
    else if (!xyz)
      report(path + " <axis xyz>", attributeText(axis, "xyz"), "three finite numbers");
    else if (std::hypot((*xyz)[0], (*xyz)[1], (*xyz)[2]) < detail::kMinAxisNorm)
      report(path + " <axis xyz>", attributeText(axis, "xyz"), "a non-zero axis");
    const TiXmlElement* limit = e->FirstChildElement("limit");
    if (!limit) {
      report(path + " <limit>", "<missing>",
             "a <limit effort=\"..\" velocity=\"..\"" +
                 std::string(j.type == "continuous" ? "" : " lower=\"..\" upper=\"..\"") +
                 "> (the actuator's torque and speed limits)");
    } else {
      std::vector<const char*> needed{"effort", "velocity"};
      if (j.type != "continuous") needed.insert(needed.begin(), {"lower", "upper"});
      for (const char* a : needed) {
        const auto v = numbers(limit, a, 1);
        const bool positive = std::strcmp(a, "effort") == 0 || std::strcmp(a, "velocity") == 0;
        if (!v)
          report(path + " <limit " + a + ">", attributeText(limit, a),
                 std::string(limit->Attribute(a) ? "a finite number"
                                                 : "a number (urdfdom would take 0 or refuse)"));
        else if (positive && !((*v)[0] > 0))
          report(path + " <limit " + a + ">", attributeText(limit, a),
                 std::strcmp(a, "effort") == 0 ? "a torque limit > 0" : "a speed limit > 0");
      }
      const auto lo = numbers(limit, "lower", 1), hi = numbers(limit, "upper", 1);
      if (j.type != "continuous" && lo && hi && !((*lo)[0] < (*hi)[0]))
        report(path + " <limit>", "[" + attributeText(limit, "lower") + ", " +
                                      attributeText(limit, "upper") + "]",
               "lower < upper");
    }
    if (e->FirstChildElement("mimic"))
      report(path + " <mimic>", "<present>",
             "no mimic: a mimic joint is a constraint, which the import does not model");
  }

  void checkInertial(const std::string& name, const TiXmlElement* link) {
    const TiXmlElement* in = link->FirstChildElement("inertial");
    if (!in) return;  // allowed for links fixed to others; checked per body in build()
    const std::string path = linkPath(name) + " <inertial>";
    const TiXmlElement* mass = in->FirstChildElement("mass");
    const auto m = numbers(mass, "value", 1);
    if (!mass)
      report(path + " <mass>", "<missing>", "a <mass value=\"kg\">");
    else if (!m)
      report(path + " <mass value>", attributeText(mass, "value"), "a finite number");
    else if ((*m)[0] < 0)
      report(path + " <mass value>", attributeText(mass, "value"), "a mass >= 0");
    const TiXmlElement* inertia = in->FirstChildElement("inertia");
    if (!inertia) {
      report(path + " <inertia>", "<missing>", "an <inertia ixx ixy ixz iyy iyz izz>");
    } else {
      for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
        if (!numbers(inertia, a, 1))
          report(path + " <inertia " + a + ">", attributeText(inertia, a), "a finite number");
    }
    if (const TiXmlElement* origin = in->FirstChildElement("origin"))
      for (const char* a : {"xyz", "rpy"})
        if (origin->Attribute(a) && !numbers(origin, a, 3))
          report(path + " <origin " + a + ">", attributeText(origin, a), "three finite numbers");
  }

  // -------------------------------------------------------------------------------
  // The Robot: depth-first from the root, fixed joints merged

  struct Part {  // a link's mass properties in its body's frame
    double m;
    Eigen::Vector3d c;
    Eigen::Matrix3d I;  // about c
  };

  void build(const urdf::ModelInterface& model, Robot& r) {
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
  void visit(const urdf::ModelInterface& model, Robot& r, const std::string& root) {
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

  int addBody(Robot& r, const std::string& link, int parent, const urdf::Joint* j,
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
  void placeLink(const urdf::ModelInterface& model, const std::string& link, int body,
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
  void placeShapes(const urdf::Link& l, int body, const Isometry& X_BL) {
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

  void feet(const urdf::ModelInterface& model, Robot& r) {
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

  std::vector<double> posture(const Robot& r) {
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

  std::string description() const {
    std::ostringstream d;
    d << "Imported by walker model import-urdf from " << json::replaceInvalidUtf8(source_) << ": "
      << links_.size() << " links, " << joints_.size() << " joints";
    if (!merged_.empty()) {
      d << "; fixed joints merged into their parents:";
      for (const std::string& j : merged_) d << " " << j;
    }
    int shapes = 0;
    for (const auto& s : shapes_) shapes += static_cast<int>(s.size());
    d << "; " << shapes << " box, cylinder and sphere shapes kept";
    if (meshes_ > 0) d << ", " << meshes_ << " meshes left out";
    d << ".";
    return d.str();
  }

  /// The Robot's own rules, with paths into the file turned into the URDF's element names.
  void validate(const Morphology& m) {
    for (JsonIssue issue : validateMorphology(m)) {
      const std::string p = issue.path;
      auto index = [&](std::size_t from) { return std::stoul(p.substr(from, p.find('/', from) - from)); };
      if (p.rfind("/feet/", 0) == 0)
        issue.path = "--feet " + quote(opt_.feet.at(index(6)));
      else if (p.rfind("/posture/", 0) == 0)
        issue.path = "--posture " + quote(p.substr(9));
      else if (p.rfind("/bodies/", 0) == 0) {
        const std::size_t end = p.find('/', 8);
        const std::size_t i = std::stoul(p.substr(8, end - 8));
        const std::string rest = end == std::string::npos ? "" : p.substr(end);
        const RobotBody& b = m.robot().bodies.at(i);
        issue.path = rest.rfind("/joint", 0) == 0 ? jointPath(b.joint.spec.name) + rest.substr(6)
                                                  : linkPath(b.name) + " (merged body)" + rest;
      }
      issues_.push_back(std::move(issue));
    }
    throwIfIssues();
  }

  const UrdfImportOptions& opt_;
  std::string source_;
  std::vector<JsonIssue> issues_;
  std::vector<std::string> notes_;
  std::map<std::string, const TiXmlElement*> links_;
  std::vector<std::string> link_order_;
  std::vector<XmlJoint> joints_;
  std::string root_;
  std::map<std::string, int> body_of_;
  std::map<std::string, Isometry> frame_in_body_;
  std::vector<std::vector<Part>> parts_;
  std::vector<std::vector<BodyShape>> shapes_;  // per body, in its frame
  int meshes_ = 0;                                // meshes seen (not kept)
  std::vector<std::vector<std::string>> body_links_;
  std::vector<std::string> merged_, clamped_;
};

}  // namespace

UrdfImport importUrdf(const std::string& urdf_text, const UrdfImportOptions& options,
                      const std::string& source) {
  return Importer(options, source).run(urdf_text);
}

UrdfImport importUrdfFile(const std::string& path, const UrdfImportOptions& options) {
  std::string text;
  try {
    text = io::readRegularFile(path, kMaxUrdfBytes);
  } catch (const io::ReadError& e) {
    if (e.kind() == io::ReadError::Kind::too_large)
      throw MorphologyError(
          path, {{"", "<a file of " + std::to_string(e.size()) + " bytes>",
                  "a URDF file of at most " + std::to_string(kMaxUrdfBytes) + " bytes"}});
    throw MorphologyError(path, {{"", "<cannot read the file: " + e.why() + ">",
                                  "a readable URDF file (a regular file)"}});
  }
  return importUrdf(text, options, path);
}

}  // namespace walker::model
