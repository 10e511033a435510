// URDF import: the checks of the XML that urdfdom does not make (urdf_importer.hpp).
#include <walker/model/urdf_import.hpp>
#include <walker/model/urdf_importer.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <set>

#include <walker/model/json_model.hpp>

namespace walker::model::urdf_detail {

namespace {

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
}  // namespace

// (urdf_importer.hpp)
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

/// At most limits::kMaxBodies links and kMaxJoints joints, before anything walks them.
void Importer::checkSize(const TiXmlElement* robot) {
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

void Importer::readXml(const TiXmlElement* robot) {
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
void Importer::checkTree() {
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

void Importer::checkJoint(const XmlJoint& j) {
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

void Importer::checkInertial(const std::string& name, const TiXmlElement* link) {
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

}  // namespace walker::model::urdf_detail
